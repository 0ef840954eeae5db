// kpe describe's criteria as a user meets them: --criterion sign gives what
// the command printed before amplitudes (the output of that binary, kept in
// tests/data/describe), a KP file without indicators falls back to sign with
// a note, HumanML3D 000000 ("kicks with his left leg") leads with the kicking
// leg, frames come in the sequence's own rate, and the SVG's rows follow
// --types and --top.
#include <gtest/gtest.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "tests/support/cli_support.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

using kpe_test::CliRun;
using kpe_test::slurp;
using kpe_test::TempDir;

CliRun kpe(const TempDir& dir, const std::string& args) { return kpe_test::run_kpe(dir, args); }

uint64_t fnv1a(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

std::string first_line_after_name(const std::string& text) {
  const size_t start = text.find('\n') + 1;
  return text.substr(start, text.find('\n', start) - start);
}

class CliDescribeCriterion : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(kpe(dir, "sample -o " + corpus + " --sequences 3 --max-frames 90 --seed 1").status, 0);
  }
  TempDir dir;
  const std::string corpus = dir.file("s.h5");
};

TEST_F(CliDescribeCriterion, SignIsTheDescriptionBeforeAmplitudes) {
  const CliRun text = kpe(dir, "describe " + corpus + " --criterion sign --device cpu");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_EQ(text.out, slurp(KPE_DESCRIBE_FIXTURES "/sample_sign.txt"));
  const CliRun json = kpe(dir, "describe " + corpus + " --criterion sign --json --device cpu");
  ASSERT_EQ(json.status, 0) << json.err;
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(json.out);
  for (auto& motion : j) {
    EXPECT_EQ(motion["criterion"], "sign");
    motion.erase("criterion");
    for (auto& run : motion["runs"]) {
      EXPECT_TRUE(run["amplitude"].is_number());
      run.erase("amplitude");
    }
  }
  const std::string before = j.dump(2) + "\n";
  EXPECT_EQ(before.size(), 808916u);
  EXPECT_EQ(fnv1a(before), 0x855cb613d3e7420full);
}

// The default criterion needs indicators: without them, sign and one note.
TEST_F(CliDescribeCriterion, KpFileWithoutIndicatorsFallsBackToSign) {
  const std::string kp = dir.file("kp.h5");
  ASSERT_EQ(kpe(dir, "extract " + corpus + " -o " + kp + " --device cpu --quiet").status, 0);
  const CliRun fallback = kpe(dir, "describe " + kp + " --json");
  ASSERT_EQ(fallback.status, 0) << fallback.err;
  EXPECT_EQ(std::count(fallback.err.begin(), fallback.err.end(), '\n'), 1) << fallback.err;
  EXPECT_NE(fallback.err.find("kpe describe: note: " + kp + " has no /indicators"), std::string::npos)
      << fallback.err;
  const CliRun sign = kpe(dir, "describe " + kp + " --json --criterion sign");
  EXPECT_EQ(sign.err, "");
  EXPECT_EQ(fallback.out, sign.out);
  const nlohmann::json j = nlohmann::json::parse(sign.out);
  ASSERT_FALSE(j[0]["runs"].empty());
  EXPECT_TRUE(j[0]["runs"][0]["amplitude"].is_null());
}

// Under amplitude every run described is at least its type's minimum (the
// JSON's own), a subset of the runs under sign; --min-amplitude in metres
// replaces a default, and a minimum above every run leaves none of its type.
TEST_F(CliDescribeCriterion, AmplitudeDescribesTheRunsThatAreLargeEnough) {
  const CliRun sign = kpe(dir, "describe " + corpus + " --criterion sign --json --device cpu --name walk_1");
  const CliRun amplitude = kpe(dir, "describe " + corpus + " --json --device cpu --name walk_1");
  ASSERT_EQ(amplitude.status, 0) << amplitude.err;
  const nlohmann::json s = nlohmann::json::parse(sign.out)[0], a = nlohmann::json::parse(amplitude.out)[0];
  EXPECT_EQ(a["criterion"], "amplitude");
  const double height = a["height"];
  EXPECT_GT(height, 1.0);
  EXPECT_LT(height, 2.0);
  EXPECT_NEAR(a["min_amplitude"]["lap"].get<double>(), 0.43, 1e-12);  // radians, whatever the height
  EXPECT_NEAR(a["min_amplitude"]["pp"].get<double>(), 0.08 * height, 1e-12);
  using Run = std::tuple<std::string, int, int64_t, int64_t>;
  const auto run_of = [](const nlohmann::json& r) {
    return Run{r["phrase"].get<std::string>(), r["sign"].get<int>(), r["frames"][0].get<int64_t>(),
               r["frames"][1].get<int64_t>()};
  };
  std::set<Run> sign_runs;
  for (const auto& r : s["runs"]) sign_runs.insert(run_of(r));
  ASSERT_FALSE(a["runs"].empty());
  EXPECT_LT(a["runs"].size(), s["runs"].size());
  for (const auto& r : a["runs"]) {
    const std::string phrase = r["phrase"], type = phrase.substr(0, phrase.find(':'));
    EXPECT_GE(r["amplitude"].get<double>(), a["min_amplitude"][type].get<double>()) << phrase;
    EXPECT_GE(r["frames"][1].get<int64_t>() - r["frames"][0].get<int64_t>() + 1, 5);
    // A differenced type's runs are sign runs; a relation's lie inside one.
    if (type != "prpp" && type != "lop")
      EXPECT_TRUE(sign_runs.count(run_of(r))) << phrase;
  }
  const CliRun no_pp =
      kpe(dir, "describe " + corpus + " --json --device cpu --name walk_1 --min-amplitude pp=100 --min-amplitude lap=7");
  ASSERT_EQ(no_pp.status, 0) << no_pp.err;
  const nlohmann::json n = nlohmann::json::parse(no_pp.out)[0];
  EXPECT_EQ(n["min_amplitude"]["pp"], 100.0);
  for (const auto& r : n["runs"]) {
    const std::string phrase = r["phrase"];
    EXPECT_NE(phrase.rfind("pp:", 0), 0u) << phrase;
    EXPECT_NE(phrase.rfind("lap:", 0), 0u) << phrase;
  }
  // (--criterion's choices are CLI11's check, whose message has a second
  // line pointing at --help, as for --profile.)
  for (const std::string bad : {"--min-amplitude pp=abc", "--min-amplitude hand=1", "--min-amplitude pp",
                                "--min-amplitude pp=-1", "--criterion loud"}) {
    const CliRun run = kpe(dir, "describe " + corpus + " --device cpu " + bad);
    EXPECT_NE(run.status, 0) << bad;
    if (bad.rfind("--min", 0) == 0) EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_NE(run.err.find(bad.substr(0, bad.find(' '))), std::string::npos) << run.err;
    EXPECT_EQ(run.out, "");
  }
}

// --types and --top choose the SVG's rows; the time axis is drawn above and
// below them.
TEST_F(CliDescribeCriterion, SvgRowsByTypeAndAmplitude) {
  const std::string svg = dir.file("walk.svg");
  const CliRun all = kpe(dir, "describe " + corpus + " --json --device cpu --name walk_1");
  ASSERT_EQ(all.status, 0) << all.err;
  const nlohmann::json runs = nlohmann::json::parse(all.out)[0]["runs"];
  // (--types before the input: the list is one argument.)
  ASSERT_EQ(kpe(dir, "describe --types pp,lap " + corpus + " --device cpu --name walk_1 --top 3 --svg " + svg).status,
            0);
  const std::string picture = slurp(svg);
  std::vector<std::string> rows;
  const std::regex row("data-phrase=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(picture.begin(), picture.end(), row); it != std::sregex_iterator(); ++it)
    rows.push_back((*it)[1]);
  // The three pp and lap phrases of largest amplitude over their type's
  // minimum, from the JSON.
  std::map<std::string, double> best;
  const nlohmann::json head = nlohmann::json::parse(all.out)[0];
  for (const auto& r : runs) {
    const std::string phrase = r["phrase"], type = phrase.substr(0, phrase.find(':'));
    if (type != "pp" && type != "lap") continue;
    const double s = r["amplitude"].get<double>() / head["min_amplitude"][type].get<double>();
    best[phrase] = std::max(best[phrase], s);
  }
  std::vector<std::pair<double, std::string>> order;
  for (const auto& [phrase, s] : best) order.push_back({-s, phrase});
  std::sort(order.begin(), order.end());
  ASSERT_GE(order.size(), 3u);
  std::set<std::string> expected{order[0].second, order[1].second, order[2].second};
  EXPECT_EQ(std::set<std::string>(rows.begin(), rows.end()), expected);
  EXPECT_EQ(rows.size(), 3u);
  EXPECT_NE(picture.find("class=\"axis-top\""), std::string::npos);
  EXPECT_NE(picture.find("class=\"axis\""), std::string::npos);
  const CliRun bad = kpe(dir, "describe " + corpus + " --device cpu --name walk_1 --types pp,hands --svg " + svg);
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.err.find("--types"), std::string::npos) << bad.err;
}

// HumanML3D 000000, "a man kicks with his left leg" (20 fps): the first
// sentence leads with the kicking leg, not with a relation of the shoulder
// that merely crosses the pelvis; frames are the clip's own, at 20 fps.
TEST(CliDescribeKick, LeadsWithTheKickingLeg) {
  const std::string clips = std::string(KPE_SHARED_DIR) + "/motion-samples/humanml3d";
  if (!std::filesystem::exists(clips + "/000000.npy")) GTEST_SKIP() << clips << " missing";
  TempDir dir;
  const std::string corpus = dir.file("hml.h5");
  ASSERT_EQ(kpe(dir, "import " + clips + " -o " + corpus).status, 0);
  const CliRun text = kpe(dir, "describe " + corpus + " --name 000000 --device cpu");
  ASSERT_EQ(text.status, 0) << text.err;
  const std::string first = first_line_after_name(text.out);
  const std::string lead = first.substr(first.find(": ") + 2, first.find(';') - first.find(": ") - 2);
  EXPECT_NE(lead.find("left "), std::string::npos) << first;
  EXPECT_TRUE(lead.find("foot") != std::string::npos || lead.find("knee") != std::string::npos ||
              lead.find("leg") != std::string::npos || lead.find("thigh") != std::string::npos)
      << first;
  EXPECT_EQ(text.out.rfind("000000 (116 frames)\n", 0), 0u) << text.out.substr(0, 80);
  const CliRun sign = kpe(dir, "describe " + corpus + " --name 000000 --device cpu --criterion sign");
  EXPECT_NE(first_line_after_name(sign.out).find(": left shoulder is in front of pelvis"), std::string::npos)
      << first_line_after_name(sign.out);
  const nlohmann::json j = nlohmann::json::parse(kpe(dir, "describe " + corpus + " --name 000000 --json --device cpu").out);
  EXPECT_EQ(j[0]["fps"], 20.0);
  EXPECT_EQ(j[0]["frames"], 116);
  for (const auto& r : j[0]["runs"]) {
    EXPECT_LE(r["frames"][1].get<int64_t>(), 115);
    EXPECT_DOUBLE_EQ(r["seconds"][0].get<double>(), r["frames"][0].get<int64_t>() / 20.0);
  }
}

}  // namespace
}  // namespace kpe
