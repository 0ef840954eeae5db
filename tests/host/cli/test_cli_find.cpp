// kpe find as a user runs it: the text and --json forms hold the runs
// counted here from the file's classes, --limit keeps the first, the run
// index appears beside the input and is rebuilt when the input changes, a
// KP file without indicators is judged by sign with one note, and bad
// queries, files and options are refused in one line with no index left.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "host/hdf5/kp_file.h"
#include "tests/support/cli_support.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

using kpe_test::TempDir;

constexpr int kColumn = 2;  // pp:left_wrist:ud

// Sequences of random-ish classes (kp_classes: runs of about 16 frames).
void write_kp(const std::string& path, const std::vector<int64_t>& lengths, uint32_t seed, bool indicators,
              std::vector<std::vector<int8_t>>* classes = nullptr) {
  KpFileHeader header = kpe_test::kp_header(KpCompression::scaleoffset, indicators);
  KpWriter writer(path, header, true, kpe_test::test_pool());
  for (size_t n = 0; n < lengths.size(); ++n) {
    const std::vector<int8_t> kp = kpe_test::kp_classes(lengths[n], kNumPhrases, seed + static_cast<uint32_t>(n));
    std::vector<float> ind(kp.size());
    for (size_t i = 0; i < kp.size(); ++i) ind[i] = 0.03f * kp[i];
    writer.append(kp.data(), indicators ? ind.data() : nullptr, lengths[n], std::vector<int64_t>{0, lengths[n]},
                  std::vector<std::string>{"seq " + std::to_string(n)});
    if (classes) classes->push_back(kp);
  }
  writer.commit();
}

// name, first, last of every run of +1 in kColumn at least m long, counted
// from the classes.
std::vector<std::tuple<std::string, int64_t, int64_t>> runs_up(const std::vector<std::vector<int8_t>>& classes, int m) {
  std::vector<std::tuple<std::string, int64_t, int64_t>> out;
  for (size_t n = 0; n < classes.size(); ++n) {
    const int64_t T = static_cast<int64_t>(classes[n].size() / kNumPhrases);
    const auto at = [&](int64_t f) { return classes[n][f * kNumPhrases + kColumn]; };
    for (int64_t f = 0; f < T;) {
      int64_t e = f;
      while (e < T && at(e) == at(f)) ++e;
      if (at(f) == 1 && e - f >= m) out.emplace_back("seq " + std::to_string(n), f, e - 1);
      f = e;
    }
  }
  return out;
}

TEST(CliFind, TextJsonAndLimitHoldTheRuns) {
  const TempDir dir;
  const std::string kp = dir.file("kp.h5");
  std::vector<std::vector<int8_t>> classes;
  write_kp(kp, {400, 30, 700}, 7, true, &classes);
  const auto expected = runs_up(classes, 5);
  ASSERT_GT(expected.size(), 5u);
  // Every class run holds 0.03 a frame: 0.15 over 5 frames, above pp's
  // default minimum at the reference height (0.08 x 1.6 m = 0.128 m): the
  // amplitude criterion keeps them all.
  const kpe_test::CliRun json = kpe_test::run_kpe(dir, "find " + kp + " pp:left_wrist:ud+ --json");
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_EQ(json.err, "");
  const nlohmann::json list = nlohmann::json::parse(json.out);
  ASSERT_EQ(list.size(), expected.size());
  for (size_t i = 0; i < list.size(); ++i) {
    const auto& [name, first, last] = expected[i];
    const nlohmann::json& m = list[i];
    EXPECT_EQ(m.size(), 5u);
    EXPECT_EQ(m["name"], name);
    EXPECT_EQ(m["first"], first);
    EXPECT_EQ(m["last"], last);
    EXPECT_DOUBLE_EQ(m["seconds"][0].get<double>(), first / 30.0);
    EXPECT_DOUBLE_EQ(m["seconds"][1].get<double>(), (last + 1) / 30.0);
    EXPECT_NEAR(m["amplitude"].get<double>(), 0.03 * (last - first + 1), 1e-5);
  }
  EXPECT_TRUE(std::filesystem::exists(kp + ".kpindex"));
  // The text: a line per match; --limit keeps the first.
  const kpe_test::CliRun text = kpe_test::run_kpe(dir, "find " + kp + " 'left wrist moves upwards' --limit 3");
  ASSERT_EQ(text.status, 0) << text.err;
  std::istringstream lines(text.out);
  std::vector<std::string> got;
  for (std::string line; std::getline(lines, line);) got.push_back(line);
  ASSERT_EQ(got.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const auto& [name, first, last] = expected[i];
    char want[200];
    std::snprintf(want, sizeof want, "%s  frames %lld-%lld (%.2f-%.2f s)  amplitude %.4g", name.c_str(),
                  static_cast<long long>(first), static_cast<long long>(last), first / 30.0, (last + 1) / 30.0,
                  static_cast<double>(static_cast<float>(0.03 * (last - first + 1))));
    EXPECT_EQ(got[i], want);
  }
  const nlohmann::json two = nlohmann::json::parse(kpe_test::run_kpe(dir, "find " + kp + " pp:left_wrist:ud+ --json --limit 2").out);
  EXPECT_EQ(two, nlohmann::json(std::vector<nlohmann::json>(list.begin(), list.begin() + 2)));
  // No match: an empty list.
  EXPECT_EQ(kpe_test::run_kpe(dir, "find " + kp + " pp:left_wrist:ud+ --json --min-run 100000").out, "[]\n");
}

TEST(CliFind, TheIndexIsRebuiltWhenTheInputChanges) {
  const TempDir dir;
  const std::string kp = dir.file("kp.h5");
  write_kp(kp, {500}, 1, true);
  ASSERT_EQ(kpe_test::run_kpe(dir, "find " + kp + " pp:left_wrist:ud+").status, 0);
  std::vector<std::vector<int8_t>> classes;
  write_kp(kp, {300, 300}, 50, true, &classes);
  const kpe_test::CliRun run = kpe_test::run_kpe(dir, "find " + kp + " pp:left_wrist:ud+ --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json list = nlohmann::json::parse(run.out);
  const auto expected = runs_up(classes, 5);
  ASSERT_EQ(list.size(), expected.size());
  for (size_t i = 0; i < list.size(); ++i) EXPECT_EQ(list[i]["first"], std::get<1>(expected[i]));
}

TEST(CliFind, WithoutIndicatorsOneNoteAndTheSign) {
  const TempDir dir;
  const std::string kp = dir.file("kp.h5");
  std::vector<std::vector<int8_t>> classes;
  write_kp(kp, {600}, 3, false, &classes);
  const kpe_test::CliRun run = kpe_test::run_kpe(dir, "find " + kp + " pp:left_wrist:ud+ --json");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_NE(run.err.find("has no /indicators"), std::string::npos) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out).size(), runs_up(classes, 5).size());
}

TEST(CliFind, RefusalsAreOneLine) {
  const TempDir dir;
  const std::string kp = dir.file("kp.h5");
  write_kp(kp, {100}, 2, true);
  kpe_test::write_text_file(dir.file("notes.txt"), "not hdf5\n");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"find " + kp + " 'left wrist flies'", "not a query: 'left wrist flies'"},
      {"find " + kp + " pp:left_wrist:ux+", "did you mean 'pp:left_wrist:ud+'?"},
      {"find " + kp + " pp:left_wrist:ud", "needs a sign"},
      {"find " + dir.file("missing.h5") + " pp:left_wrist:ud+", "missing.h5"},
      {"find " + dir.file("notes.txt") + " pp:left_wrist:ud+", "notes.txt"},
      {"find " + kp + " pp:left_wrist:ud+ --criterion big", "--criterion"},
      {"find " + kp + " pp:left_wrist:ud+ --min-amplitude pp=-1", "--min-amplitude"},
      {"find " + kp + " pp:left_wrist:ud+ --min-run 0", "--min-run 0"},
      {"find " + kp + " pp:left_wrist:ud+ --limit 0", "--limit"},
      {"find " + kp, "query"},
  };
  for (const auto& [args, part] : cases) {
    const kpe_test::CliRun run = kpe_test::run_kpe(dir, args);
    EXPECT_NE(run.status, 0) << args;
    EXPECT_EQ(run.out, "") << args;
    // A usage error adds CLI11's "Run with --help ..." line, as in every command.
    std::string err = run.err;
    const std::string help = "Run with --help for more information.\n";
    if (err.ends_with(help)) err.resize(err.size() - help.size());
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << run.err;
    EXPECT_NE(run.err.find(part), std::string::npos) << args << ": " << run.err;
  }
  // Refused before anything was read: no index.
  EXPECT_FALSE(std::filesystem::exists(kp + ".kpindex"));
}

}  // namespace
}  // namespace kpe
