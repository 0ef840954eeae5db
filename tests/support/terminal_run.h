// Running the `kpe` binary (KPE_BINARY) with its stderr on a terminal (a
// pseudo-terminal), as a user at a shell sees it: where kpe draws its
// progress bars. Stdout goes to a file, as in run_kpe.
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "tests/support/cli_support.h"

namespace kpe_test {

// `kpe ARGS` with stderr on a new pseudo-terminal: `err` is what the
// terminal received (its line discipline turns "\n" into "\r\n").
inline CliRun run_kpe_on_terminal(const TempDir& dir, const std::string& args) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) throw std::runtime_error("no pseudo-terminal");
  // Opened before the fork, so that the terminal exists until the child,
  // which inherits it, exits: reading the master then ends with EIO.
  const int terminal = open(ptsname(master), O_RDWR | O_NOCTTY);
  if (terminal < 0) throw std::runtime_error("cannot open the pseudo-terminal");
  const std::string out = dir.file("stdout.txt");
  const std::string command = "exec '" KPE_BINARY "' " + args + " >'" + out + "'";
  const pid_t child = fork();
  if (child == 0) {
    dup2(terminal, STDERR_FILENO);
    close(terminal);
    close(master);
    setenv("LP_NUM_THREADS", "2", 1);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(terminal);
  std::string err;
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(master, buffer, sizeof buffer);
    if (n > 0) err.append(buffer, static_cast<size_t>(n));
    else if (n < 0 && errno == EINTR) continue;
    else break;
  }
  close(master);
  int raw = 0;
  waitpid(child, &raw, 0);
  CliRun run{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), err};
  std::remove(out.c_str());
  return run;
}

}  // namespace kpe_test
