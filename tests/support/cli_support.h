// Running the `kpe` binary (KPE_BINARY, set by the test target) as a user
// would, with stdout and stderr captured; a validation message on its stderr
// fails the test.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/support/test_hdf5_support.h"

namespace kpe_test {

struct CliRun {
  int status;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs `kpe ARGS` with stdout and stderr captured to files in `dir`, after
// the shell command `limits` (such as "ulimit -v 1048576") when given.
inline CliRun run_kpe(const TempDir& dir, const std::string& args, const std::string& limits = "") {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string command = (limits.empty() ? "" : limits + "; ") + "LP_NUM_THREADS=2 '" KPE_BINARY "' " + args +
                              " >'" + out + "' 2>'" + err + "'";
  const int raw = std::system(command.c_str());
  CliRun run{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
  std::remove(out.c_str());
  std::remove(err.c_str());
  // Under a validation layer (.ci/run) kpe prints each message as such a
  // line (host/vulkan/validation_messages.h): any fails the running test.
  EXPECT_EQ(run.err.find("vulkan validation:"), std::string::npos) << "kpe " << args << ":\n" << run.err;
  return run;
}

}  // namespace kpe_test
