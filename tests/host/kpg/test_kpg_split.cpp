// Sequences longer than a batch in `kpe kpg eval` and `kpe describe`: read,
// extracted and consumed in pieces, with the runs that cross a piece carried
// over, they give the same samples, descriptions and timelines at a budget
// of a few frames as in one batch, and as the whole sequence extracted
// outside the pipeline and scored in one piece. The peak memory of either
// over a sequence of millions of frames stays within --memory plus a fixed
// overhead.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "engine/kp/extract_cpu.h"
#include "engine/kp/phrase_availability.h"
#include "engine/kpg/prompt_generation.h"
#include "engine/motion/synthetic_motion.h"
#include "host/extract/extract_run.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/kp_file.h"
#include "host/describe/describe_run.h"
#include "host/kpg/kpg_eval_run.h"
#include "tests/support/peak_memory_support.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

using kpe_test::TempDir;

// A few frames per batch (16 KB over the 0.8 to 2.4 KB of a KP frame with
// its motion and indicators), so most runs cross a piece boundary; and one
// batch.
constexpr int64_t kTinyBudget = 16 << 10, kWholeBudget = int64_t{1} << 30;

// `sequences` walkers of these lengths at these rates, each with a prompt of
// the KPG benchmark: every 197th generated one, so all categories come up.
CorpusData walking_corpus(int64_t sequences) {
  const std::vector<int64_t> lengths{600, 45, 2, 1500, 130, 3, 900, 400};
  const std::vector<double> fps{30.0, 60.0, 20.0, 30.0, 29.97, 12.5, 30.0, 24.0};
  const std::vector<Prompt> prompts = generate_prompts({});
  const Catalog& catalog = Catalog::get(Profile::paper);
  CorpusData data;
  data.skeleton = "kp17";
  data.num_joints = kNumJoints;
  for (int64_t n = 0; n < sequences; ++n) {
    const int64_t length = lengths[n % lengths.size()];
    const std::vector<float> walk = synthetic_walk(length, 5 + n);
    data.joints.insert(data.joints.end(), walk.begin(), walk.end());
    data.offsets.push_back(data.offsets.back() + length);
    data.names.push_back("walk " + std::to_string(n));
    data.texts.push_back(prompt_text(prompts[(197 * n) % prompts.size()], catalog));
    data.sequence_fps.push_back(fps[n % fps.size()]);
  }
  return data;
}

// First, so that in a run of the whole binary the forked kpe starts from a
// small test process (see peak_rss_of_kpe). Unsplit, kpg eval would hold
// about 1.6 GB and describe 4.7 GB.
TEST(KpgSplitMemory, OneLongSequenceStaysWithinTheBudget) {
  TempDir dir;
  const std::string corpus = dir.file("long.h5");
  constexpr int64_t kFrames = 2'000'000;
  kpe_test::write_unwritten_corpus(corpus, kFrames, "left wrist moves upwards");
  const int64_t memory_mib = 16;
  const int64_t bound = (memory_mib << 20) + kpe_test::kFixedOverheadBytes;
  const std::string memory = std::to_string(memory_mib);
  const int64_t eval = kpe_test::peak_rss_of_kpe({"kpg", "eval", "--motions", corpus, "--device", "cpu", "--memory",
                                                  memory, "--threads", "2", "--quiet", "-o", dir.file("r.json")});
  EXPECT_LT(eval, bound) << "kpg eval peak RSS " << eval / (1 << 20) << " MiB";
  EXPECT_NE(kpe_test::read_file_bytes(dir.file("r.json")).find("\"long\""), std::string::npos);
  const int64_t describe = kpe_test::peak_rss_of_kpe(
      {"describe", corpus, "--device", "cpu", "--memory", memory, "--svg", dir.file("long.svg")});
  EXPECT_LT(describe, bound) << "describe peak RSS " << describe / (1 << 20) << " MiB";
  EXPECT_NE(kpe_test::read_file_bytes(dir.file("long.svg")).find("2000000 frames"), std::string::npos);
}

// describe reads a KP file in pieces too: with indicators, each frame is 5
// bytes per phrase, and the reader's chunk caches (a row of chunks of each
// dataset) come out of the budget.
TEST(KpgSplitMemory, DescribeOfALongKpFileWithIndicatorsStaysWithinTheBudget) {
  TempDir dir;
  const std::string kp = dir.file("long.kp.h5");
  constexpr int64_t kFrames = 2'000'000;
  kpe_test::write_constant_kp_file(kp, kFrames);
  const int64_t memory_mib = 16;
  const int64_t bound = (memory_mib << 20) + kpe_test::kFixedOverheadBytes;
  const std::string memory = std::to_string(memory_mib);
  const int64_t svg = kpe_test::peak_rss_of_kpe({"describe", kp, "--memory", memory, "--svg", dir.file("long.svg")});
  EXPECT_LT(svg, bound) << "describe --svg peak RSS " << svg / (1 << 20) << " MiB";
  EXPECT_NE(kpe_test::read_file_bytes(dir.file("long.svg")).find("2000000 frames"), std::string::npos);
  const int64_t json = kpe_test::peak_rss_of_kpe({"describe", kp, "--memory", memory, "--json"});
  EXPECT_LT(json, bound) << "describe --json peak RSS " << json / (1 << 20) << " MiB";
}

void expect_same_samples(const std::vector<KpgSample>& a, const std::vector<KpgSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t n = 0; n < a.size(); ++n) {
    SCOPED_TRACE(a[n].name + ": " + a[n].prompt);
    EXPECT_EQ(a[n].name, b[n].name);
    EXPECT_EQ(a[n].prompt, b[n].prompt);
    EXPECT_EQ(a[n].target, b[n].target);
    EXPECT_EQ(a[n].hit, b[n].hit);
    EXPECT_EQ(a[n].frames, b[n].frames);
    EXPECT_EQ(a[n].activity, b[n].activity);  // exactly
    EXPECT_EQ(a[n].hit_sign, b[n].hit_sign);
    EXPECT_EQ(a[n].hit_amplitude, b[n].hit_amplitude);
    EXPECT_EQ(a[n].amplitude, b[n].amplitude);  // exactly: the same sums in the same order
  }
}

KpgEvalResult eval_at(const std::string& corpus, int64_t memory, Criterion criterion = Criterion::sign) {
  KpgEvalRequest r;
  r.criterion = criterion;
  r.motions = corpus;
  r.device = "cpu";
  r.threads = 2;
  r.quiet = true;
  r.memory_budget = memory;
  return run_kpg_eval(r);
}

TEST(KpgSplit, SamplesAreTheSameAtAnyBudget) {
  TempDir dir;
  const std::string corpus = dir.file("walks.h5");
  write_corpus(corpus, walking_corpus(24), false);
  const KpgEvalResult whole = eval_at(corpus, kWholeBudget);
  const KpgEvalResult split = eval_at(corpus, kTinyBudget);
  expect_same_samples(split.samples, whole.samples);
  // The adaptive criterion's intensity and the heights, on split sequences.
  expect_same_samples(eval_at(corpus, kTinyBudget, Criterion::adaptive).samples,
                      eval_at(corpus, kWholeBudget, Criterion::adaptive).samples);
  EXPECT_EQ(split.frames, whole.frames);
  EXPECT_EQ(split.score.accuracy, whole.score.accuracy);
  int hits = 0, misses = 0;
  for (const KpgSample& s : whole.samples) (s.hit.value_or(false) ? hits : misses) += 1;
  EXPECT_GT(hits, 3);  // the test sees prompts that hold, and ones that do not
  EXPECT_GT(misses, 3);

  // The whole corpus extracted as one batch outside the pipeline, each
  // motion scored in one piece.
  const CorpusReader reader = CorpusReader::open(corpus);
  const Catalog& catalog = Catalog::get(Profile::paper);
  const std::vector<uint8_t> available = phrase_availability(reader.skeleton(), catalog);
  ThreadPool pool(2);
  CpuExtractor cpu({Profile::paper, default_threshold(Profile::paper), available}, pool);
  const MotionBatch batch = reader.read(0, reader.sequences(), pool);
  std::vector<int8_t> kp(batch.frames() * kNumPhrases);
  std::vector<float> indicators(kp.size());
  cpu.extract(view_of(batch), {kp.data(), indicators.data()});
  const SampleScoring scoring{{Criterion::sign, 5, {}}, default_threshold(Profile::paper)};
  std::vector<KpgSample> reference;
  for (int64_t n = 0; n < reader.sequences(); ++n) {
    const KpSequence seq{kp.data() + batch.offsets[n] * kNumPhrases, batch.offsets[n + 1] - batch.offsets[n]};
    const float* joints = batch.joints.data() + batch.offsets[n] * kNumJoints * 3;
    reference.push_back(score_motion(reader.names()[n], reader.texts()[n], split.samples[n].target, seq,
                                     indicators.data() + batch.offsets[n] * kNumPhrases,
                                     standing_height(joints, seq.frames), catalog, available, scoring));
  }
  expect_same_samples(split.samples, reference);
}

DescribeResult describe_at(const std::string& input, int64_t memory, const std::string& name = "") {
  DescribeRequest r;
  r.input = input;
  r.name = name;
  r.device = "cpu";
  r.threads = 2;
  r.memory_budget = memory;
  r.timeline = !name.empty();
  return run_describe(r);
}

// Outputs of megabytes: the first difference, not gtest's diff of the whole.
void expect_same_text(const std::string& a, const std::string& b) {
  const auto [ia, ib] = std::mismatch(a.begin(), a.end(), b.begin(), b.end());
  if (ia == a.end() && ib == b.end()) return;
  const size_t at = static_cast<size_t>(ia - a.begin());
  ADD_FAILURE() << "outputs of " << a.size() << " and " << b.size() << " bytes differ at byte " << at << ": '"
                << a.substr(at, 80) << "' vs '" << b.substr(at, 80) << "'";
}

std::string svg_of(const DescribeResult& result) {
  const DescribedMotion& m = result.motions.at(0);
  return kp_timeline_svg(m.timeline.value(), Catalog::get(result.profile), result.available,
                         {m.name, m.kp_fps, 5});
}

// A corpus and its KP file (with indicators, for the magnitudes), every
// sequence and one long one with its timeline.
TEST(DescribeSplit, DescriptionsAndTimelinesAreTheSameAtAnyBudget) {
  TempDir dir;
  const std::string corpus = dir.file("walks.h5");
  const CorpusData data = walking_corpus(8);
  write_corpus(corpus, data, false);
  ExtractRequest extract;
  extract.corpus = corpus;
  extract.output = dir.file("walks.kp.h5");
  extract.device = "cpu";
  extract.indicators = true;
  extract.quiet = true;
  extract.threads = 2;
  run_extract(extract);
  for (const std::string& input : {corpus, extract.output}) {
    SCOPED_TRACE(input);
    const std::string whole = describe_json(describe_at(input, kWholeBudget));
    expect_same_text(describe_json(describe_at(input, kTinyBudget)), whole);
    EXPECT_NE(whole.find("\"magnitude\""), std::string::npos);
    const DescribeResult one = describe_at(input, kWholeBudget, "walk 3");  // 1,500 frames
    ASSERT_EQ(one.motions.size(), 1u);
    EXPECT_GT(one.motions[0].description.runs.size(), 10u);
    const DescribeResult one_split = describe_at(input, kTinyBudget, "walk 3");
    expect_same_text(describe_json(one_split), describe_json(one));
    expect_same_text(svg_of(one_split), svg_of(one));
  }
  // The corpus described directly is its KP file described, its frames in
  // each sequence's own rate.
  DescribeResult from_kp = describe_at(extract.output, kTinyBudget);
  for (size_t n = 0; n < from_kp.motions.size(); ++n)
    to_source_rate(from_kp.motions[n].description, 30.0, data.sequence_fps[n], data.offsets[n + 1] - data.offsets[n]);
  expect_same_text(describe_json(describe_at(corpus, kTinyBudget)), describe_json(from_kp));
}

}  // namespace
}  // namespace kpe
