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
#include <vector>

#include "engine/base/utf8.h"
#include "tests/host/import/import_fixtures.h"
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

// One line, ended by its newline, with no other control byte and nothing
// that is not UTF-8 in it.
inline void expect_one_clean_line(const std::string& err) {
  ASSERT_FALSE(err.empty());
  EXPECT_EQ(err.back(), '\n');
  const std::string line = err.substr(0, err.size() - 1);
  for (const char c : line) {
    const auto byte = static_cast<unsigned char>(c);
    EXPECT_FALSE(byte < 0x20 || byte == 0x7f) << "control byte " << int{byte} << " in: " << line;
  }
  EXPECT_TRUE(kpe::is_valid_utf8(line)) << line;
}

// `kpe import FILE OPTIONS` fails: non-zero status (not a signal), one clean
// line naming the file and holding every one of `shown`, no output left
// behind, and with `peak_budget` (bytes) a peak RSS under it. Returns the line.
inline std::string expect_import_fails(const std::string& name, const std::string& bytes,
                                       std::initializer_list<std::string> shown, const std::string& options = "",
                                       int64_t peak_budget = 0) {
  SCOPED_TRACE(name);
  TempDir dir;
  const std::filesystem::path file = dir.path() / name;
  write_file(file, bytes);
  const auto before = dir.entries();
  std::vector<std::string> args{"import", file.string(), "-o", dir.file("c.h5"), "-q"};
  std::istringstream words(options);
  for (std::string word; words >> word;) args.push_back(word);
  const MeasuredKpeRun run = measured_run_of_kpe(args, dir.file("stderr.txt"));
  EXPECT_GT(run.status, 0) << "exit status " << run.status << " (-1: a signal)";
  expect_one_clean_line(run.err);
  EXPECT_NE(run.err.find(file.string() + ":"), std::string::npos) << run.err;
  for (const std::string& s : shown) EXPECT_NE(run.err.find(s), std::string::npos) << s << " not in " << run.err;
  EXPECT_EQ(dir.entries().size(), before.size()) << "output left behind";
  if (peak_budget > 0) {
    EXPECT_LT(run.peak_rss, peak_budget) << "peak RSS " << (run.peak_rss >> 20) << " MiB";
  }
  return run.err;
}

}  // namespace kpe_test
