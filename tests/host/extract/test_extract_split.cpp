// Sequences longer than a batch: `kpe extract` and `kpe verify` split them
// across batches with halo frames, and the output is byte for byte the same
// as an unsplit run and the unsplit CPU reference (CPU and Vulkan, both
// profiles, with indicators, at each sequence's own rate). The memory of a
// run over a sequence of millions of frames stays within --memory plus a
// fixed overhead, and a chunked, compressed /joints is inflated about once.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "engine/kp/extract_cpu.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/synthetic_motion.h"
#include "host/extract/extract_run.h"
#include "host/extract/verify_run.h"
#include "host/hdf5/corpus_file.h"
#include "tests/support/peak_memory_support.h"
#include "tests/support/test_hdf5_support.h"
#include "tests/support/vulkan_test_support.h"

namespace kpe {
namespace {

using kpe_test::kFixedOverheadBytes;
using kpe_test::peak_rss_of_kpe;
using kpe_test::TempDir;
using kpe_test::write_unwritten_corpus;

// Walkers of these lengths at these rates: long sequences at 30 fps and
// resampled ones, short ones, and one of the 2 frames KP needs.
CorpusData mixed_corpus() {
  const std::vector<int64_t> lengths{300, 45, 2, 1000, 130, 3};
  CorpusData data;
  data.skeleton = "kp17";
  data.num_joints = kNumJoints;
  data.sequence_fps = {30.0, 60.0, 20.0, 30.0, 29.97, 12.5};
  for (size_t n = 0; n < lengths.size(); ++n) {
    const std::vector<float> walk = synthetic_walk(lengths[n], 11 + n);
    data.joints.insert(data.joints.end(), walk.begin(), walk.end());
    data.offsets.push_back(data.offsets.back() + lengths[n]);
    data.names.push_back("walk " + std::to_string(n));
  }
  return data;
}

struct KpContents {
  std::vector<int8_t> kp;
  std::vector<float> indicators;
  std::vector<int64_t> offsets;
  std::vector<std::string> names;
};

KpContents read_kp_file(const std::string& path) {
  const KpReader reader = KpReader::open(path);
  return {reader.read_kp(0, reader.frames()), reader.read_indicators(0, reader.frames()), reader.offsets(),
          reader.names()};
}

void expect_same_bytes(const KpContents& a, const KpContents& b) {
  EXPECT_EQ(a.offsets, b.offsets);
  EXPECT_EQ(a.names, b.names);
  ASSERT_EQ(a.kp.size(), b.kp.size());
  ASSERT_EQ(a.indicators.size(), b.indicators.size());
  EXPECT_EQ(0, std::memcmp(a.kp.data(), b.kp.data(), a.kp.size()));
  EXPECT_EQ(0, std::memcmp(a.indicators.data(), b.indicators.data(), a.indicators.size() * sizeof(float)));
}

// The CPU extraction of the whole corpus as one batch, outside the pipeline.
KpContents cpu_reference(const std::string& corpus, Profile profile) {
  const CorpusReader reader = CorpusReader::open(corpus);
  const Catalog& catalog = Catalog::get(profile);
  ThreadPool pool(2);
  CpuExtractor cpu({profile, default_threshold(profile), phrase_availability(reader.skeleton(), catalog)}, pool);
  const MotionBatch batch = reader.read(0, reader.sequences(), pool);
  KpContents out{std::vector<int8_t>(batch.frames() * kNumPhrases), std::vector<float>(batch.frames() * kNumPhrases),
                 batch.offsets, batch.names};
  cpu.extract(view_of(batch), {out.kp.data(), out.indicators.data()});
  return out;
}

KpContents extract_at(const TempDir& dir, const std::string& corpus, const std::string& device, Profile profile,
                      int64_t memory_budget) {
  ExtractRequest request;
  request.corpus = corpus;
  request.output = dir.file("out-" + std::to_string(memory_budget) + ".kp.h5");
  request.device = device;
  request.profile = profile;
  request.indicators = true;
  request.quiet = true;
  request.memory_budget = memory_budget;
  request.threads = 2;
  const ExtractSummary summary = run_extract(request);
  // Small budgets really split: more batches than sequences.
  if (memory_budget < (int64_t{1} << 20)) {
    EXPECT_GT(summary.batches, 6);
  }
  return read_kp_file(request.output);
}

class SplitExtraction : public ::testing::TestWithParam<std::tuple<std::string, Profile>> {};

TEST_P(SplitExtraction, IsByteIdenticalToUnsplit) {
  const auto& [device, profile] = GetParam();
  if (device == "vulkan") KPE_REQUIRE_VULKAN();
  TempDir dir;
  const std::string corpus = dir.file("corpus.h5");
  write_corpus(corpus, mixed_corpus(), false);
  // 1 byte: batches of one frame; 64 KB: a few frames; 1 GB: one batch.
  const KpContents whole = extract_at(dir, corpus, device, profile, int64_t{1} << 30);
  for (int64_t memory : {int64_t{1}, int64_t{64} << 10}) {
    SCOPED_TRACE("--memory " + std::to_string(memory) + " bytes");
    expect_same_bytes(extract_at(dir, corpus, device, profile, memory), whole);
  }
  if (device == "cpu") expect_same_bytes(whole, cpu_reference(corpus, profile));
}

INSTANTIATE_TEST_SUITE_P(DevicesAndProfiles, SplitExtraction,
                         ::testing::Combine(::testing::Values("cpu", "vulkan"),
                                            ::testing::Values(Profile::paper, Profile::official)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" +
                                  std::string(profile_id(std::get<1>(info.param)));
                         });

// verify compares each frame once, halos aside, and finds the same as
// unsplit.
TEST(SplitVerify, ComparesEveryFrameOnce) {
  TempDir dir;
  const std::string corpus = dir.file("corpus.h5");
  write_corpus(corpus, mixed_corpus(), false);
  const std::string device = vk::testing::missing_device_reason().empty() ? "vulkan" : "cpu";
  VerifyRequest request{corpus, device, Profile::paper, std::nullopt, int64_t{1} << 30, true};
  const VerifyReport whole = run_verify(request);
  request.memory_budget = 1;
  const VerifyReport split = run_verify(request);
  EXPECT_EQ(split.frames, CorpusReader::open(corpus).kp_frames(0, 6));
  EXPECT_EQ(split.frames, whole.frames);
  for (int t = 0; t < kNumPhraseTypes; ++t) {
    EXPECT_EQ(split.comparison.types[t].cells, whole.comparison.types[t].cells) << t;
    EXPECT_EQ(split.comparison.types[t].differing, whole.comparison.types[t].differing) << t;
    EXPECT_EQ(split.comparison.types[t].max_indicator_diff, whole.comparison.types[t].max_indicator_diff) << t;
  }
}

TEST(SplitMemory, OneLongSequenceStaysWithinTheBudget) {
  TempDir dir;
  const std::string corpus = dir.file("long.h5");
  constexpr int64_t kFrames = 2'000'000;  // unsplit: about 1.5 GB in extract, 8.6 GB in verify
  write_unwritten_corpus(corpus, kFrames);
  const int64_t memory_mib = 16;
  const int64_t bound = (memory_mib << 20) + kFixedOverheadBytes;
  const int64_t extract = peak_rss_of_kpe({"extract", corpus, "-o", dir.file("out.kp.h5"), "--device", "cpu",
                                           "--memory", std::to_string(memory_mib), "--compression", "gzip",
                                           "--threads", "2", "--quiet"});
  EXPECT_LT(extract, bound) << "extract peak RSS " << extract / (1 << 20) << " MiB";
  EXPECT_EQ(KpReader::open(dir.file("out.kp.h5")).offsets(), (std::vector<int64_t>{0, kFrames}));
  const int64_t verify = peak_rss_of_kpe({"verify", corpus, "--device", "cpu", "--memory",
                                          std::to_string(memory_mib), "--quiet"});
  EXPECT_LT(verify, bound) << "verify peak RSS " << verify / (1 << 20) << " MiB";
}

// Bytes this process has read through read(2)-like calls, from /proc.
int64_t bytes_read_so_far() {
  std::ifstream io("/proc/self/io");
  std::string key;
  int64_t value = 0;
  while (io >> key >> value)
    if (key == "rchar:") return value;
  return -1;
}

// A /joints of 20,000-frame gzip chunks read by batches of a few hundred
// frames: each chunk is read from the file (and inflated) about once, not
// once per batch that touches it.
TEST(SplitChunks, EachChunkIsReadAboutOnce) {
  if (bytes_read_so_far() < 0) GTEST_SKIP() << "no /proc/self/io";
  TempDir dir;
  const std::string corpus = dir.file("chunked.h5");
  CorpusData data;
  data.skeleton = "kp17";
  data.num_joints = kNumJoints;
  for (int n = 0; n < 5; ++n) {
    const std::vector<float> walk = synthetic_walk(20'000, 3 + n);
    data.joints.insert(data.joints.end(), walk.begin(), walk.end());
    data.offsets.push_back(data.offsets.back() + 20'000);
    data.names.push_back("walk " + std::to_string(n));
  }
  write_corpus(corpus, data, false, 6, 20'000);
  const int64_t file_bytes = static_cast<int64_t>(std::filesystem::file_size(corpus));
  ExtractRequest request;
  request.corpus = corpus;
  request.output = dir.file("out.kp.h5");
  request.device = "cpu";
  request.quiet = true;
  request.threads = 2;
  request.memory_budget = int64_t{16} << 20;
  const int64_t before = bytes_read_so_far();
  const ExtractSummary summary = run_extract(request);
  const int64_t read = bytes_read_so_far() - before;
  EXPECT_GT(summary.batches, 25);  // several batches per chunk
  EXPECT_LT(read, 2 * file_bytes) << read << " bytes read of a " << file_bytes << "-byte corpus";
}

// An extendible /joints whose one gzip chunk holds a million frames, 300
// of them inside the dataset: only those are inflated, so the run costs
// what its frames do (inflating the whole chunk takes 204 MB), and the
// output is the contiguous corpus's.
TEST(SplitChunks, ChunksFarLargerThanTheFramesCostWhatTheFramesDo) {
  TempDir dir;
  CorpusData data;
  data.skeleton = "kp17";
  data.num_joints = kNumJoints;
  data.joints = synthetic_walk(300, 5);
  data.offsets = {0, 300};
  data.names = {"walk"};
  write_corpus(dir.file("plain.h5"), data, false);
  for (bool shuffle : {false, true}) {
    SCOPED_TRACE(shuffle ? "shuffled" : "not shuffled");
    const std::string corpus = dir.file(shuffle ? "huge-shuffled.h5" : "huge.h5");
    ASSERT_NO_FATAL_FAILURE(
        kpe_test::copy_with_gzip_joints(dir.file("plain.h5"), corpus, {1'000'000, kNumJoints, 3}, shuffle, true));
    const std::string out = dir.file(shuffle ? "huge-shuffled.kp.h5" : "huge.kp.h5");
    const int64_t peak = peak_rss_of_kpe({"extract", corpus, "-o", out, "--device", "cpu", "--memory", "16",
                                          "--threads", "2", "--quiet"});
    // A shuffled chunk is inflated whole: its fourth byte plane starts
    // three quarters in.
    if (!shuffle) {
      EXPECT_LT(peak, (int64_t{16} << 20) + kFixedOverheadBytes) << peak / (1 << 20) << " MiB";
    }
    ExtractRequest request;
    request.corpus = dir.file("plain.h5");
    request.output = dir.file("plain.kp.h5");
    request.device = "cpu";
    request.quiet = true;
    request.force = true;
    run_extract(request);
    const KpReader got = KpReader::open(out), expected = KpReader::open(dir.file("plain.kp.h5"));
    ASSERT_EQ(got.frames(), expected.frames());
    EXPECT_EQ(got.read_kp(0, got.frames()), expected.read_kp(0, expected.frames()));
  }
}

}  // namespace
}  // namespace kpe
