// The checks of a `kpe import` of a hostile file: it fails with one clean
// line naming the file and the item, leaves nothing behind, and (for the
// memory items) stays under a peak-memory budget.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/host/import/import_fixtures.h"
#include "tests/support/cli_support.h"
#include "tests/support/error_message.h"
#include "tests/support/peak_memory_support.h"
#include "tests/support/temp_dir.h"

namespace kpe_test {

// synthetic_bvh with its first `from` replaced by `to`.
inline std::string bvh_with(const std::string& from, const std::string& to) {
  std::string text = synthetic_bvh();
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// The address space a hostile import runs under: a regression then fails
// with bad_alloc (and the test with it) rather than taking the machine.
inline constexpr int64_t kHostileAddressSpaceBytes = int64_t{2} << 30;

// `kpe import FILE OPTIONS` fails: non-zero status (not a signal), one clean
// line naming the file (or `named`, a file beside it) and holding every one
// of `shown`, no output left behind, and with `peak_budget` (bytes) a peak
// RSS under it. `beside`: more files (name, content) written next to FILE.
// Returns the line.
inline std::string expect_import_fails(const std::string& name, const std::string& bytes,
                                       std::initializer_list<std::string> shown, const std::string& options = "",
                                       int64_t peak_budget = 0,
                                       const std::vector<std::pair<std::string, std::string>>& beside = {},
                                       const std::string& named = "") {
  SCOPED_TRACE(name);
  TempDir dir;
  const std::filesystem::path file = dir.path() / name;
  write_file(file, bytes);
  for (const auto& [other, content] : beside) write_file(dir.path() / other, content);
  const auto before = dir.entries();
  std::vector<std::string> args{"import", file.string(), "-o", dir.file("c.h5"), "-q"};
  std::istringstream words(options);
  for (std::string word; words >> word;) args.push_back(word);
  const MeasuredRun run = measured_kpe_run(args, kHostileAddressSpaceBytes);
  const std::string& err = run.err;
  EXPECT_GT(run.status, 0) << "exit status " << run.status << " (-1: a signal)";
  expect_one_clean_line(err);
  const std::string expected_name = named.empty() ? file.string() : (dir.path() / named).string();
  EXPECT_NE(err.find(expected_name + ":"), std::string::npos) << err;
  for (const std::string& s : shown) EXPECT_NE(err.find(s), std::string::npos) << s << " not in " << err;
  EXPECT_EQ(dir.entries().size(), before.size()) << "output left behind";
  if (peak_budget > 0) {
    EXPECT_LT(run.peak_rss, peak_budget) << "peak RSS " << (run.peak_rss >> 20) << " MiB";
  }
  return err;
}

}  // namespace kpe_test
