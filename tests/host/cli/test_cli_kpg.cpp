// kpe kpg as a user runs it: prompts equal to the release where the catalog
// determines them, eval reports (JSON, CSV, Markdown) that hold what the run
// computed, one-line errors that leave no output behind.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/kpg/prompt_generation.h"
#include "engine/motion/skeleton.h"
#include "engine/motion/synthetic_motion.h"
#include "host/hdf5/corpus_file.h"
#include "host/kpg/kpg_eval_run.h"
#include "tests/support/engine_test_support.h"
#include "tests/support/cli_support.h"
#include "tests/support/numpy_python.h"
#include "tests/support/terminal_run.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

using kpe_test::CliRun;
using kpe_test::TempDir;
using kpe_test::slurp;

CliRun kpe(const TempDir& dir, const std::string& args) { return kpe_test::run_kpe(dir, args); }

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Synthetic walkers, each given one generated prompt as its text.
CorpusData prompted_corpus(int64_t sequences) {
  CorpusData data = corpus_data_of(synthetic_corpus({sequences, 30, 120, 5}));
  data.names.clear();
  data.texts.clear();
  const std::vector<Prompt> prompts = generate_prompts({.seed = 3});
  for (int64_t n = 0; n < sequences; ++n) {
    data.names.push_back("rep" + std::to_string(n % 2) + "/" + std::to_string(n));
    data.texts.push_back(prompt_text(prompts[(n * 97) % prompts.size()], Catalog::get(Profile::paper)));
  }
  return data;
}

TEST(CliKpg, Help) {
  TempDir dir;
  for (const char* sub : {"kpg prompts", "kpg eval", "describe"}) {
    const CliRun help = kpe(dir, std::string(sub) + " --help");
    EXPECT_EQ(help.status, 0) << sub;
    EXPECT_NE(help.out.find("Usage"), std::string::npos) << sub;
  }
  EXPECT_NE(kpe(dir, "kpg").status, 0);  // a subcommand is required
}

TEST(CliKpg, Prompts) {
  TempDir dir;
  const CliRun release = kpe(dir, "kpg prompts");
  ASSERT_EQ(release.status, 0) << release.err;
  const std::vector<std::string> lines = split_lines(release.out);
  ASSERT_EQ(lines.size(), 7776u);
  const auto reference = kpe_test::reference_dir() / "kpg.txt";
  if (std::filesystem::exists(reference)) {
    const std::vector<std::string> released = kpe_test::read_lines(reference);
    for (size_t i = 0; i < 1528; ++i) ASSERT_EQ(lines[i], released[i]) << "line " << i + 1;
  }
  // --wording fixed changes exactly the 81 PDP flips that start with "towards".
  const std::vector<std::string> fixed = split_lines(kpe(dir, "kpg prompts --wording fixed").out);
  ASSERT_EQ(fixed.size(), lines.size());
  int changed = 0;
  for (size_t i = 0; i < lines.size(); ++i)
    if (fixed[i] != lines[i]) {
      ++changed;
      EXPECT_EQ(fixed[i].rfind(lines[i] + " ", 0), 0u) << fixed[i];
    }
  EXPECT_EQ(changed, 81);
  EXPECT_EQ(split_lines(kpe(dir, "kpg prompts --pairs 2").out).size(), 1528u + 32u);
  EXPECT_EQ(kpe(dir, "kpg prompts --seed 5").out, kpe(dir, "kpg prompts --seed 5").out);
  EXPECT_NE(kpe(dir, "kpg prompts --seed 5").out, release.out);

  const std::string out = dir.file("kpg.txt");
  ASSERT_EQ(kpe(dir, "kpg prompts -o " + out).status, 0);
  EXPECT_EQ(slurp(out), release.out);
  const CliRun again = kpe(dir, "kpg prompts -o " + out);
  EXPECT_NE(again.status, 0);
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  EXPECT_EQ(kpe(dir, "kpg prompts --seed 1 -o " + out + " --force").status, 0);
}

TEST(CliKpg, EvalReports) {
  TempDir dir;
  const std::string corpus = dir.file("gen.h5");
  write_corpus(corpus, prompted_corpus(40), false);
  const std::string json = dir.file("r.json"), csv = dir.file("s.csv"), md = dir.file("row.md");
  const CliRun run = kpe(dir, "kpg eval --motions " + corpus + " -o " + json + " --csv " + csv + " --markdown " + md +
                                  " --device cpu");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("KPG accuracy"), std::string::npos) << run.out;

  KpgEvalRequest request;
  request.motions = corpus;
  request.device = "cpu";
  const KpgEvalResult expected = run_kpg_eval(request);
  const nlohmann::json report = nlohmann::json::parse(slurp(json));
  EXPECT_DOUBLE_EQ(report["accuracy"].get<double>(), expected.score.accuracy);
  EXPECT_EQ(report["evaluated"].get<int64_t>(), 40);
  EXPECT_EQ(report["not_evaluated"].get<int64_t>(), 0);
  EXPECT_DOUBLE_EQ(report["activity"].get<double>(), expected.score.activity);
  EXPECT_EQ(report["replications"]["count"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(report["replications"]["conf_interval"].get<double>(), expected.score.replications->conf_interval);
  int64_t category_count = 0;
  for (const auto& [_, v] : report["per_category"].items()) category_count += v["count"].get<int64_t>();
  EXPECT_EQ(category_count, 40);
  ASSERT_EQ(report["samples"].size(), 40u);
  const std::vector<std::string> rows = split_lines(slurp(csv));
  ASSERT_EQ(rows.size(), 41u);
  EXPECT_EQ(rows[0], "name,prompt,category,hit,first_frame,last_frame,hit_amplitude,amplitude");
  EXPECT_DOUBLE_EQ(report["accuracy_amplitude"].get<double>(), expected.amplitude_score.accuracy);
  EXPECT_EQ(report["criterion"], "sign");
  int hits = 0;
  for (size_t n = 0; n < 40; ++n) {
    const auto& s = report["samples"][n];
    const KpgSample& e = expected.samples[n];
    EXPECT_EQ(s["name"], e.name);
    EXPECT_EQ(s["prompt"], e.prompt);
    EXPECT_EQ(s["category"], category_id(e.target.category));
    EXPECT_EQ(s["hit"].get<bool>(), *e.hit);
    EXPECT_EQ(s["hit_amplitude"].get<bool>(), *e.hit_amplitude);
    EXPECT_EQ(s["amplitude"].is_null(), !e.amplitude);
    if (e.amplitude) EXPECT_DOUBLE_EQ(s["amplitude"].get<double>(), *e.amplitude);
    hits += *e.hit;
    if (e.frames) {
      EXPECT_EQ(s["frames"], nlohmann::json::array({e.frames->first, e.frames->last}));
      EXPECT_NE(rows[n + 1].find("," + std::to_string(e.frames->first) + "," + std::to_string(e.frames->last)),
                std::string::npos);
    } else {
      EXPECT_TRUE(s["frames"].is_null());
    }
    EXPECT_EQ(rows[n + 1].rfind(e.name + ",", 0), 0u);
  }
  EXPECT_DOUBLE_EQ(expected.score.accuracy, hits / 40.0);
  EXPECT_EQ(split_lines(slurp(md)).size(), 3u);
}

// Walkers written as an smpl corpus (no eyes, so a prompt naming one is not
// evaluated), the last one standing still (so a motion prompt misses), named
// with the characters CSV must quote.
CorpusData csv_corpus() {
  const CorpusData walkers = corpus_data_of(synthetic_corpus({4, 30, 60, 7}));
  const Skeleton& smpl = skeleton_by_name("smpl");
  CorpusData data;
  data.skeleton = "smpl";
  data.num_joints = 24;
  data.names = {"plain", "a,b", "say \"hi\"", "two\nlines"};
  data.texts = {"left wrist is above left knee", "left elbow is at the left of left eye",
                "left wrist moves upwards", "left wrist moves upwards"};
  for (size_t n = 0; n < 4; ++n) {
    const int64_t first = walkers.offsets[n], frames = walkers.offsets[n + 1] - first;
    for (int64_t f = 0; f < frames; ++f) {
      const int64_t source = n == 3 ? first : first + f;  // the last: its first frame throughout
      std::vector<float> frame(24 * 3, 0.0f);
      for (int j = 0; j < kNumJoints; ++j)
        for (int k = 0; k < 3 && smpl.kp_index[j] >= 0; ++k) frame[smpl.kp_index[j] * 3 + k] = walkers.joints[(source * kNumJoints + j) * 3 + k];
      data.joints.insert(data.joints.end(), frame.begin(), frame.end());
    }
    data.offsets.push_back(data.offsets.back() + frames);
  }
  return data;
}

// --csv read back by Python's csv module: every row has the header's eight
// fields (a miss and a prompt not evaluated too), and each row's fields are
// the JSON report's sample, names with commas, quotes and newlines included.
TEST(CliKpg, EvalCsvParses) {
  if (!kpe_test::has_numpy_python()) GTEST_SKIP() << kpe_test::kNumpyPython << " missing";
  TempDir dir;
  const std::string corpus = dir.file("gen.h5"), json = dir.file("r.json"), csv = dir.file("s.csv");
  write_corpus(corpus, csv_corpus(), false);
  const CliRun run = kpe(dir, "kpg eval --motions " + corpus + " -o " + json + " --csv " + csv + " --device cpu");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json samples = nlohmann::json::parse(slurp(json))["samples"];
  ASSERT_EQ(samples.size(), 4u);
  // The corpus gives every kind of row.
  EXPECT_EQ(samples[0]["hit"], true);
  EXPECT_TRUE(samples[1]["hit"].is_null());
  EXPECT_EQ(samples[3]["hit"], false);
  kpe_test::run_numpy_script(dir.path(), R"(
import csv, json, sys
with open(sys.argv[1], newline="") as f:
    rows = list(csv.reader(f))
for n, row in enumerate(rows):
    if len(row) != len(rows[0]):
        sys.exit("row %d has %d fields, the header %d: %r" % (n, len(row), len(rows[0]), row))
json.dump(rows, open(sys.argv[2], "w"))
)", "'" + csv + "' '" + dir.file("rows.json") + "'");
  ASSERT_FALSE(HasFatalFailure());
  const nlohmann::json rows = nlohmann::json::parse(slurp(dir.file("rows.json")));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0], nlohmann::json::array({"name", "prompt", "category", "hit", "first_frame", "last_frame",
                                            "hit_amplitude", "amplitude"}));
  for (size_t n = 0; n < 4; ++n) {
    const nlohmann::json& s = samples[n];
    const nlohmann::json& row = rows[n + 1];
    EXPECT_EQ(row[0], s["name"]);
    EXPECT_EQ(row[1], s["prompt"]);
    EXPECT_EQ(row[2], s["category"]);
    EXPECT_EQ(row[3], s["hit"].is_null() ? "" : s["hit"].get<bool>() ? "1" : "0") << n;
    const bool framed = !s["frames"].is_null();
    EXPECT_EQ(row[4], framed ? std::to_string(s["frames"][0].get<int64_t>()) : "") << n;
    EXPECT_EQ(row[5], framed ? std::to_string(s["frames"][1].get<int64_t>()) : "") << n;
    EXPECT_EQ(row[6], s["hit_amplitude"].is_null() ? "" : s["hit_amplitude"].get<bool>() ? "1" : "0") << n;
    EXPECT_EQ(row[7].get<std::string>().empty(), s["amplitude"].is_null()) << n;
    if (!s["amplitude"].is_null()) EXPECT_NEAR(std::stod(row[7].get<std::string>()), s["amplitude"].get<double>(), 1e-8);
  }
}

// --criterion: the primary fields follow it, accuracy stays the sign rule's;
// with every minimum 0 the amplitude criterion is the sign rule, sample by
// sample; bad values are refused with one line.
TEST(CliKpg, EvalCriteria) {
  TempDir dir;
  const std::string corpus = dir.file("gen.h5");
  write_corpus(corpus, prompted_corpus(40), false);
  const auto report = [&](const std::string& options) {
    const std::string json = dir.file("r.json");
    const CliRun run = kpe(dir, "kpg eval --motions " + corpus + " -o " + json + " --force --device cpu " + options);
    EXPECT_EQ(run.status, 0) << run.err;
    return nlohmann::json::parse(slurp(json));
  };
  const nlohmann::json sign = report(""), amplitude = report("--criterion amplitude");
  EXPECT_EQ(amplitude["criterion"], "amplitude");
  EXPECT_EQ(amplitude["accuracy"], sign["accuracy"]);
  EXPECT_EQ(amplitude["accuracy_amplitude"], sign["accuracy_amplitude"]);
  int64_t hits = 0;
  for (size_t n = 0; n < 40; ++n) {
    EXPECT_EQ(amplitude["samples"][n]["hit"], sign["samples"][n]["hit_amplitude"]);
    EXPECT_EQ(amplitude["samples"][n]["hit_sign"], sign["samples"][n]["hit"]);
    hits += amplitude["samples"][n]["hit"].get<bool>();
  }
  EXPECT_DOUBLE_EQ(amplitude["replications"]["mean"].get<double>(), hits / 40.0);  // two of 20, each its share

  const nlohmann::json zero =
      report("--criterion amplitude --min-amplitude pp=0 --min-amplitude pdp=0 --min-amplitude prpp=0 "
             "--min-amplitude lop=0 --min-amplitude lap=0 --min-amplitude gvp=0");
  EXPECT_EQ(zero["accuracy_amplitude"], zero["accuracy"]);
  for (size_t n = 0; n < 40; ++n) {
    EXPECT_EQ(zero["samples"][n]["hit"], sign["samples"][n]["hit"]) << n;
    EXPECT_EQ(zero["samples"][n]["frames"], sign["samples"][n]["frames"]) << n;
  }
  const nlohmann::json adaptive = report("--criterion adaptive");
  EXPECT_EQ(adaptive["criterion"], "adaptive");
  EXPECT_EQ(adaptive["accuracy"], sign["accuracy"]);

  const CliRun unknown = kpe(dir, "kpg eval --motions " + corpus + " --device cpu --criterion size");
  EXPECT_NE(unknown.status, 0);
  EXPECT_EQ(split_lines(unknown.err).front(), "--criterion: size not in {sign,amplitude,adaptive}");
  for (const char* bad : {"pp", "xx=1", "pp=-1"}) {
    const CliRun run = kpe(dir, "kpg eval --motions " + corpus + " --device cpu --min-amplitude " + bad);
    EXPECT_NE(run.status, 0) << bad;
    ASSERT_EQ(split_lines(run.err).size(), 1u) << bad << ": " << run.err;
    EXPECT_EQ(run.err.rfind(std::string("kpe: --min-amplitude '") + bad + "'", 0), 0u) << run.err;
    EXPECT_TRUE(run.out.empty()) << bad;
  }
}

// On a terminal kpg eval draws its bar, which counts motions (one per
// prompt), not frames.
TEST(CliKpg, EvalBarCountsMotions) {
  TempDir dir;
  const std::string corpus = dir.file("gen.h5");
  write_corpus(corpus, prompted_corpus(40), false);
  const CliRun run = kpe_test::run_kpe_on_terminal(dir, "kpg eval --motions " + corpus + " --device cpu");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("\rkpg eval ["), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("40/40 motions"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("frames"), std::string::npos) << run.err;
}

void expect_clean_failure(const TempDir& dir, const std::string& args, std::initializer_list<std::string> mentions) {
  const auto before = dir.entries();
  const CliRun run = kpe(dir, args);
  EXPECT_NE(run.status, 0) << args;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  for (const std::string& m : mentions) EXPECT_NE(run.err.find(m), std::string::npos) << m << " not in " << run.err;
  EXPECT_EQ(dir.entries().size(), before.size()) << "files left behind by: " << args;
}

TEST(CliKpg, EvalBadInput) {
  TempDir dir;
  const std::string out = dir.file("r.json");
  const std::string sample = dir.file("sample.h5");
  ASSERT_EQ(kpe(dir, "sample -o " + sample + " --sequences 3").status, 0);
  expect_clean_failure(dir, "kpg eval --motions " + sample + " -o " + out + " --device cpu", {sample, "/texts"});
  CorpusData bad = prompted_corpus(4);
  bad.texts[2] = "somebody dances";
  const std::string bad_path = dir.file("bad.h5");
  write_corpus(bad_path, bad, false);
  expect_clean_failure(dir, "kpg eval --motions " + bad_path + " -o " + out + " --device cpu",
                       {bad_path, "'" + bad.names[2] + "'", "not a KPG prompt", "somebody dances"});
  expect_clean_failure(dir, "kpg eval --motions " + dir.file("missing.h5") + " --device cpu", {"missing.h5"});
  expect_clean_failure(dir, "kpg eval --motions " + bad_path + " --min-run 0", {"min-run"});
}

// Two sampled walkers, walk_0 and walk_1, and their KP file with indicators.
class CliDescribe : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(kpe(dir, "sample -o " + corpus + " --sequences 2 --seed 3").status, 0);
    ASSERT_EQ(kpe(dir, "extract " + corpus + " -o " + kp + " --device cpu --indicators --quiet").status, 0);
  }
  TempDir dir;
  const std::string corpus = dir.file("walk.h5"), kp = dir.file("kp.h5"), svg = dir.file("walk.svg");
};

// A corpus described directly equals its KP file (extracted with indicators)
// described (under sign: a KP file holds no heights to scale the amplitude
// minimums by); the SVG is written for one sequence only; --memory is checked.
TEST_F(CliDescribe, CorpusAndKpFile) {
  const CliRun from_corpus =
      kpe(dir, "describe " + corpus + " --name walk_1 --json --criterion sign --device cpu --svg " + svg);
  ASSERT_EQ(from_corpus.status, 0) << from_corpus.err;
  const CliRun from_kp = kpe(dir, "describe " + kp + " --name walk_1 --json --criterion sign");
  ASSERT_EQ(from_kp.status, 0) << from_kp.err;
  EXPECT_EQ(from_corpus.out, from_kp.out);
  const nlohmann::json j = nlohmann::json::parse(from_kp.out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["name"], "walk_1");
  EXPECT_GT(j[0]["runs"].size(), 0u);
  for (const auto& run : j[0]["runs"]) {
    const int64_t first = run["frames"][0], last = run["frames"][1];
    EXPECT_GE(last - first + 1, 5);
    EXPECT_DOUBLE_EQ(run["seconds"][0].get<double>(), first / 30.0);
  }
  EXPECT_NE(slurp(svg).find("</svg>"), std::string::npos);
  const CliRun text = kpe(dir, "describe " + kp + " --max-phrases 3");
  ASSERT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("walk_0 ("), std::string::npos);
  EXPECT_NE(text.out.find("walk_1 ("), std::string::npos);
  EXPECT_NE(text.out.find(" s (frames 0-"), std::string::npos);

  expect_clean_failure(dir, "describe " + kp + " --name nobody", {kp, "'nobody'"});
  expect_clean_failure(dir, "describe " + kp + " --svg " + dir.file("two.svg"), {kp, "--name"});
  // --memory as extract takes it.
  const CliRun bounded = kpe(dir, "describe " + kp + " --name walk_1 --json --criterion sign --memory 16");
  ASSERT_EQ(bounded.status, 0) << bounded.err;
  EXPECT_EQ(bounded.out, from_kp.out);
  const CliRun too_little = kpe(dir, "describe " + kp + " --memory 8");
  EXPECT_NE(too_little.status, 0);
  EXPECT_NE(too_little.err.find("--memory: must be an integer from 16 to 1048576, not 8"), std::string::npos)
      << too_little.err;
}

// --svg alone writes the SVG and nothing on stdout; with --text or --json it
// writes both; --text and --json exclude each other.
TEST_F(CliDescribe, SvgIsTheOneOutputUnlessBothAreAsked) {
  const CliRun alone = kpe(dir, "describe " + kp + " --name walk_1 --svg " + svg);
  ASSERT_EQ(alone.status, 0) << alone.err;
  EXPECT_EQ(alone.out, "");
  EXPECT_NE(slurp(svg).find("</svg>"), std::string::npos);
  const CliRun text = kpe(dir, "describe " + kp + " --name walk_1 --text --force --svg " + svg);
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_EQ(text.out, kpe(dir, "describe " + kp + " --name walk_1").out);
  EXPECT_EQ(text.out.rfind("walk_1 (", 0), 0u) << text.out;
  std::filesystem::remove(svg);
  const CliRun json = kpe(dir, "describe " + kp + " --name walk_1 --json --svg " + svg);
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_EQ(nlohmann::json::parse(json.out)[0]["name"], "walk_1");
  EXPECT_NE(slurp(svg).find("</svg>"), std::string::npos);
  const CliRun both = kpe(dir, "describe " + kp + " --json --text");
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.err.find("--text"), std::string::npos) << both.err;
}

// A name given without its dataset prefix, or with a typo, is refused with
// the names meant (at most three, escaped) and the command that lists them.
TEST(CliKpg, DescribeSuggestsTheNamesMeant) {
  TempDir dir;
  CorpusData data = corpus_data_of(synthetic_corpus({5, 30, 40, 2}));
  data.names = {"bandai-namco/dataset-1_kick_normal_001", "bandai-namco/dataset-1_walk_normal_001",
                "evil\x1b[2J_kick_normal_001", "b/kick_normal_001", "c/kick_normal_001"};
  const std::string corpus = dir.file("bandai.h5");
  write_corpus(corpus, data, false);
  const std::string info = "(`kpe info --names " + corpus + "` lists its 5 names)";
  expect_clean_failure(dir, "describe " + corpus + " --name kick_normal_001 --device cpu",
                       {corpus + ": no sequence 'kick_normal_001'; did you mean 'bandai-namco/dataset-1_kick_normal_001', "
                                 "'evil\\x1b[2J_kick_normal_001' or 'b/kick_normal_001'? " + info});
  expect_clean_failure(dir, "describe " + corpus + " --name bandai-namco/dataset-1_walk_nromal_001 --device cpu",
                       {"; did you mean 'bandai-namco/dataset-1_walk_normal_001'? " + info});
  expect_clean_failure(dir, "describe " + corpus + " --name somebody --device cpu",
                       {corpus + ": no sequence 'somebody' " + info});
}

}  // namespace
}  // namespace kpe
