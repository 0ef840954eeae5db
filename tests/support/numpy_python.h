// Debian's /usr/bin/python3 with NumPy, for tests that check against files
// or values NumPy produces (the python3 on the PATH may be a pyenv without
// it). Tests skip cleanly when it is missing.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace kpe_test {

inline constexpr const char* kNumpyPython = "/usr/bin/python3";

inline bool has_numpy_python() {
  static const bool found =
      std::filesystem::exists(kNumpyPython) &&
      std::system((std::string(kNumpyPython) + " -c 'import numpy' >/dev/null 2>&1").c_str()) == 0;
  return found;
}

// Writes `script` to dir/script.py and runs it with the arguments; a
// failing script fails the test.
inline void run_numpy_script(const std::filesystem::path& dir, const std::string& script,
                             const std::string& arguments) {
  const std::filesystem::path path = dir / "script.py";
  std::ofstream(path, std::ios::binary) << script;
  const std::string command = std::string(kNumpyPython) + " " + path.string() + " " + arguments;
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
}

}  // namespace kpe_test
