// Outputs under attack, as a user runs kpe: --memory is a ceiling, not a
// reservation (a 16 GB budget on a small corpus runs in little memory and
// gives the output of a small one); `kpe sample` streams its corpus (memory
// does not grow with --sequences); a corpus holding one name twice, or a
// whole-read dataset declaring a billion values it does not store, is one
// line before anything is written; an output name too long for the
// filesystem is one line before any work.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/motion/synthetic_motion.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "tests/support/cli_support.h"
#include "tests/support/peak_memory_support.h"

namespace kpe {
namespace {

using kpe_test::error_of;
using kpe_test::expect_mentions;
using kpe_test::MeasuredRun;
using kpe_test::TempDir;

// The address space a run gets: a run that reserved its whole 16 GB budget
// (or read a billion declared values) fails under it instead of taking the
// machine's memory.
constexpr int64_t kAddressSpace = int64_t{2} << 30;

// Walkers, each captioned (the prompts kpg eval takes).
std::string write_sample_corpus(const TempDir& dir, int64_t sequences) {
  const std::string path = dir.file("c.h5");
  CorpusData data = corpus_data_of(synthetic_corpus({sequences, 60, 300, 5}));
  data.texts.assign(data.names.size(), "left wrist moves upwards");
  write_corpus(path, data, false);
  return path;
}

// A failed run: exit 1, one line holding every one of `shown`, and the
// folder as it was before.
void expect_refused(const TempDir& dir, const MeasuredRun& run, const std::vector<std::string>& before,
                    std::initializer_list<std::string> shown) {
  EXPECT_EQ(run.status, 1) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  for (const std::string& s : shown) EXPECT_NE(run.err.find(s), std::string::npos) << s << " not in " << run.err;
  EXPECT_EQ(dir.entries(), before) << "output left behind";
}

// Replaces /names of the corpus at `path`.
void replace_names(const std::string& path, const std::vector<std::string>& names) {
  Hdf5Lock lock;
  const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  ASSERT_GE(H5Ldelete(file.get(), "names", H5P_DEFAULT), 0);
  write_string_dataset(file.get(), "names", names, path);
}

// --- --memory is a ceiling ---

TEST(CliHostileOutputs, ALargeMemoryBudgetOnASmallCorpusTakesWhatTheCorpusNeeds) {
  TempDir dir;
  const std::string corpus = write_sample_corpus(dir, 200);
  const std::string small = dir.file("small.kp.h5"), large = dir.file("large.kp.h5");
  const MeasuredRun reference = kpe_test::measured_kpe_run(
      {"extract", corpus, "-o", small, "--device", "cpu", "--threads", "2", "--memory", "256", "--quiet"});
  ASSERT_EQ(reference.status, 0) << reference.err;
  const MeasuredRun run = kpe_test::measured_kpe_run(
      {"extract", corpus, "-o", large, "--device", "cpu", "--threads", "2", "--memory", "16384", "--quiet"},
      kAddressSpace);
  ASSERT_EQ(run.status, 0) << run.err;
  // What the corpus needs (a few MB of KP frames), not the budget.
  EXPECT_LT(run.peak_rss, reference.peak_rss + (int64_t{64} << 20));
  Hdf5Lock lock;
  const H5Handle a = open_hdf5_file(small).file, b = open_hdf5_file(large).file;
  EXPECT_EQ(read_string_dataset(a.get(), "names", small, nullptr), read_string_dataset(b.get(), "names", large, nullptr));
  EXPECT_EQ(read_int64_dataset(a.get(), "offsets", small), read_int64_dataset(b.get(), "offsets", large));
  const KpReader ra = KpReader::open(small), rb = KpReader::open(large);
  EXPECT_EQ(ra.read_kp(0, ra.frames()), rb.read_kp(0, rb.frames()));
}

TEST(CliHostileOutputs, VerifyKpgEvalAndDescribeTakeALargeBudgetAsACeilingToo) {
  TempDir dir;
  const std::string corpus = write_sample_corpus(dir, 100);
  const std::vector<std::vector<std::string>> runs = {
      {"verify", corpus, "--device", "cpu", "--quiet"},
      {"kpg", "eval", "--motions", corpus, "--device", "cpu", "--threads", "2", "--quiet", "-o", dir.file("r.json")},
      {"describe", corpus, "--device", "cpu", "--name", "walk_3", "--json"},
  };
  for (std::vector<std::string> args : runs) {
    args.insert(args.end(), {"--memory", "16384"});
    const MeasuredRun run = kpe_test::measured_kpe_run(args, kAddressSpace);
    EXPECT_EQ(run.status, 0) << args[0] << ": " << run.err;
    EXPECT_LT(run.peak_rss, int64_t{256} << 20) << args[0];
  }
}

// --- kpe sample streams ---

TEST(CliHostileOutputs, SampleMemoryDoesNotGrowWithTheSequences) {
  TempDir dir;
  const auto sample_peak = [&](int64_t sequences) {
    const std::string out = dir.file("s" + std::to_string(sequences) + ".h5");
    const int64_t peak = kpe_test::peak_rss_of_kpe({"sample", "-o", out, "--sequences", std::to_string(sequences),
                                                    "--min-frames", "30", "--max-frames", "60"});
    std::filesystem::remove(out);
    return peak;
  };
  const int64_t few = sample_peak(1000), many = sample_peak(10000);
  // Held whole, 10,000 sequences of 45 frames are 90 MB, twice.
  EXPECT_LT(many, few + (int64_t{24} << 20)) << "1,000: " << few / (1 << 20) << " MiB, 10,000: "
                                              << many / (1 << 20) << " MiB";
}

TEST(CliHostileOutputs, SampleWritesTheCorpusItWroteWhole) {
  TempDir dir;
  const SyntheticCorpusSpec spec{40, 30, 200, 7};
  const std::string streamed = dir.file("streamed.h5"), whole = dir.file("whole.h5");
  const kpe_test::CliRun run = kpe_test::run_kpe(dir, "sample -o " + streamed + " --sequences 40 --min-frames 30 "
                                                      "--max-frames 200 --seed 7");
  ASSERT_EQ(run.status, 0) << run.err;
  write_corpus(whole, corpus_data_of(synthetic_corpus(spec)), false);
  const CorpusData a = read_corpus(streamed), b = read_corpus(whole);
  ASSERT_EQ(a.joints.size(), b.joints.size());
  EXPECT_EQ(std::memcmp(a.joints.data(), b.joints.data(), a.joints.size() * sizeof(float)), 0);
  EXPECT_EQ(a.offsets, b.offsets);
  EXPECT_EQ(a.names, b.names);
  EXPECT_EQ(a.texts, b.texts);
  EXPECT_EQ(a.sequence_fps, b.sequence_fps);
  EXPECT_EQ(a.skeleton, b.skeleton);
  EXPECT_EQ(a.fps, b.fps);
}

// --- Names are keys ---

TEST(CliHostileOutputs, ExtractRefusesACorpusHoldingOneNameTwice) {
  TempDir dir;
  const std::string corpus = write_sample_corpus(dir, 4);
  replace_names(corpus, {"walk_0", "walk_1", "walk_2", "walk_1"});
  const auto before = dir.entries();
  const MeasuredRun run =
      kpe_test::measured_kpe_run({"extract", corpus, "-o", dir.file("kp.h5"), "--device", "cpu", "--quiet"});
  expect_refused(dir, run, before, {corpus + ":", "'/names'", "'walk_1' is there twice", "entries 1 and 3"});
}

TEST(CliHostileOutputs, WriteCorpusRefusesANameTwiceAndNulBytes) {
  TempDir dir;
  CorpusData data = corpus_data_of(synthetic_corpus({3, 30, 40, 1}));
  data.names = {"a", "b", "a"};
  const std::string path = dir.file("c.h5");
  expect_mentions(error_of([&] { write_corpus(path, data, false); }), {path, "'a' is there twice", "entries 0 and 2"});
  data.names = {"a", std::string("b\0c", 3), "d"};
  expect_mentions(error_of([&] { write_corpus(path, data, false); }), {path, "sequence 1", "'b\\x00c'", "NUL"});
  EXPECT_TRUE(dir.entries().empty());
}

// --- Whole reads cost what the file stores ---

TEST(CliHostileOutputs, OffsetsDeclaringABillionEntriesAreNotRead) {
  TempDir dir;
  const std::string corpus = write_sample_corpus(dir, 2);
  {
    Hdf5Lock lock;
    const H5Handle file(H5Fopen(corpus.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    ASSERT_GE(H5Ldelete(file.get(), "offsets", H5P_DEFAULT), 0);
    const hsize_t dims[1] = {1000000000}, chunk[1] = {65536};
    const H5Handle space(H5Screate_simple(1, dims, nullptr));
    const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), 1, chunk);
    H5Pset_deflate(dcpl.get(), 6);
    const H5Handle offsets(
        H5Dcreate2(file.get(), "offsets", H5T_STD_I64LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
    ASSERT_TRUE(offsets.valid());
  }
  const auto before = dir.entries();
  const MeasuredRun run = kpe_test::measured_kpe_run(
      {"extract", corpus, "-o", dir.file("kp.h5"), "--device", "cpu", "--quiet"}, kAddressSpace);
  expect_refused(dir, run, before, {corpus + ":", "'/offsets'", "declares 1000000000 values", "stores 0"});
  EXPECT_LT(run.peak_rss, int64_t{128} << 20);
}

// --- Names too long for the filesystem, refused before any work ---

// An input that would fail at once if read: the output's error comes first.
std::string unreadable_input(const TempDir& dir, const std::string& name) {
  const std::string path = dir.file(name);
  kpe_test::write_text_file(path, "not what kpe reads\n");
  return path;
}

TEST(CliHostileOutputs, OutputNamesTooLongAreRefusedBeforeAnyWork) {
  TempDir dir;
  const std::string long_name = dir.file(std::string(300, 'n') + ".h5");
  // ./././... resolves to the folder, but the path is over PATH_MAX.
  std::string long_path = dir.path().string() + "/";
  while (long_path.size() < 4200) long_path += "./";
  long_path += "out.h5";
  const std::string bvh = unreadable_input(dir, "in.bvh"), h5 = unreadable_input(dir, "in.h5");
  const auto before = dir.entries();
  for (const std::string& output : {long_name, long_path}) {
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {"import", bvh, "-o", output, "-q"},
             {"extract", h5, "-o", output, "--device", "cpu", "--quiet"},
             {"decode", "--weights", h5, "--latents", h5, "-o", output, "--device", "cpu", "--quiet"},
             {"sample", "-o", output},
             {"kpg", "eval", "--motions", h5, "-o", output, "--quiet"},
         }) {
      SCOPED_TRACE(args[0] + (output == long_name ? " (long name)" : " (long path)"));
      const MeasuredRun run = kpe_test::measured_kpe_run(args);
      expect_refused(dir, run, before, {"too long"});
      EXPECT_EQ(run.err.find("in."), std::string::npos) << "the input was read first: " << run.err;
    }
  }
}

}  // namespace
}  // namespace kpe
