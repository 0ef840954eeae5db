#include "host/hdf5/contained_call.h"

#include <fcntl.h>
#include <hdf5.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>

#include "engine/base/error.h"
#include "engine/base/format_bytes.h"

namespace kpe {
namespace {

std::atomic<uint64_t> calls_started{0};

// ---- In the child ----------------------------------------------------------

void limit_child(const ContainmentLimits& limits, size_t address_space) {
  // The forking thread's signal mask and handlers are not the child's.
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  signal(SIGALRM, SIG_DFL);
  signal(SIGXCPU, SIG_DFL);
  // What the C library prints as it aborts (a damaged heap corrupts its
  // allocator's) would break kpe's one-line error: the pipe says it all.
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null >= 0) {
    ::dup2(null, STDERR_FILENO);
    ::close(null);
  }
  const rlim_t seconds = static_cast<rlim_t>(std::ceil(limits.seconds));
  const rlimit cpu{seconds, seconds + 1};
  setrlimit(RLIMIT_CPU, &cpu);
  if (address_space > 0) {  // 0: unknown (no /proc), and a limit below it would refuse every file
    const rlimit memory{address_space + limits.extra_bytes, address_space + limits.extra_bytes};
    setrlimit(RLIMIT_AS, &memory);
  }
  alarm(static_cast<unsigned>(seconds) + 1);  // the parent kills first; this covers a parent gone
}

herr_t note_allocation_failure(unsigned, const H5E_error2_t* err, void* out) {
  if (err->min_num == H5E_CANTALLOC || err->min_num == H5E_NOSPACE) *static_cast<bool*>(out) = true;
  return 0;
}

// ---- In the parent ---------------------------------------------------------

// Bytes of address space this process has mapped now (VmSize); 0 when
// /proc cannot tell.
size_t address_space_now() {
  std::ifstream statm("/proc/self/statm");
  size_t pages = 0;
  statm >> pages;
  return pages * static_cast<size_t>(sysconf(_SC_PAGESIZE));
}

std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", seconds);
  return text;
}

// Collects what the child sends and waits for it, up to `seconds` in all;
// kills it on overrun. The wait status, or nullopt when it overran.
std::optional<int> collect(pid_t child, int in_fd, double seconds, std::string& output, const std::string& context) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  bool eof = false;
  long sleep_ns = 50'000;
  while (true) {
    if (!eof) {
      pollfd pending{in_fd, POLLIN, 0};
      ::poll(&pending, 1, 1);  // at most 1 ms, so that the deadline is kept
      char chunk[65536];
      ssize_t n;
      while ((n = ::read(in_fd, chunk, sizeof chunk)) > 0) output.append(chunk, static_cast<size_t>(n));
      if (n == 0) eof = true;
    }
    int status = 0;
    const pid_t done = eof ? ::waitpid(child, &status, WNOHANG) : 0;
    if (done == child) return status;
    if (done < 0 && errno != EINTR)
      throw InputError(context + ": cannot check the HDF5 file (waitpid: " + std::strerror(errno) + ")");
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(child, SIGKILL);
      while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
      }
      return std::nullopt;
    }
    if (eof) {  // the child is exiting: wait in short, growing steps
      const timespec pause{0, sleep_ns};
      nanosleep(&pause, nullptr);
      sleep_ns = std::min(sleep_ns * 2, 1'000'000L);
    }
  }
}

}  // namespace

void send_to_parent(int out_fd, const void* bytes, size_t size) {
  const char* p = static_cast<const char*>(bytes);
  while (size > 0) {
    const ssize_t n = ::write(out_fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ::_exit(1);  // the parent is gone
    p += n;
    size -= static_cast<size_t>(n);
  }
}

void end_contained(int out_fd, ContainedExit code, const std::string& message) {
  send_to_parent(out_fd, message.data(), message.size());
  ::_exit(static_cast<int>(code));
}

void end_if_out_of_memory(int out_fd) {
  bool out_of_memory = false;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, note_allocation_failure, &out_of_memory);
  if (out_of_memory) end_contained(out_fd, ContainedExit::out_of_memory);
}

std::string run_contained(const std::string& context, const std::string& what, const ContainmentLimits& limits,
                          const std::function<void(int out_fd)>& body) {
  ++calls_started;
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0)
    throw InputError(context + ": cannot check the HDF5 file (pipe: " + std::strerror(errno) + ")");
  const size_t address_space = address_space_now();
  const pid_t child = ::fork();
  if (child < 0) {
    const int error = errno;
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    throw InputError(context + ": cannot check the HDF5 file (fork: " + std::strerror(error) + ")");
  }
  if (child == 0) {
    ::close(pipe_fds[0]);
    limit_child(limits, address_space);
    body(pipe_fds[1]);
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  ::fcntl(pipe_fds[0], F_SETFL, O_NONBLOCK);
  std::string output;
  std::optional<int> status;
  try {
    status = collect(child, pipe_fds[0], limits.seconds, output, context);
  } catch (...) {
    ::close(pipe_fds[0]);
    throw;
  }
  ::close(pipe_fds[0]);

  const std::string damaged = context + ": damaged HDF5 file (";
  const std::string overran = damaged + "reading " + what + " took over " + seconds_text(limits.seconds) + ")";
  if (!status) throw InputError(overran);
  if (WIFSIGNALED(*status)) {
    const int signal = WTERMSIG(*status);
    if (signal == SIGXCPU || signal == SIGALRM) throw InputError(overran);
    throw InputError(damaged + "the HDF5 library crashed reading " + what + ": " + strsignal(signal) + ")");
  }
  switch (WEXITSTATUS(*status)) {
    case 0: return output;
    case static_cast<int>(ContainedExit::refused): throw InputError(context + ": " + output);
    case static_cast<int>(ContainedExit::out_of_memory):
      throw InputError(damaged + "reading " + what + " needed over " + format_bytes(limits.extra_bytes) + ")");
    default:
      throw InputError(damaged + "the HDF5 library failed reading " + what + ": exit status " +
                       std::to_string(WEXITSTATUS(*status)) + ")");
  }
}

uint64_t contained_calls_started() { return calls_started; }

}  // namespace kpe
