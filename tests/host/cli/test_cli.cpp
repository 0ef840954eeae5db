// The kpe command line as a user runs it: exit statuses, one-line errors that
// name the file and the problem, no output left behind on failure, --force,
// and extract on cpu and vulkan giving the same classes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "engine/kp/extract_cpu.h"
#include "engine/kp/kp_compare.h"
#include "engine/motion/synthetic_motion.h"
#include "host/hdf5/atomic_output.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/corpus_writer.h"
#include "host/hdf5/kp_file.h"
#include "tests/host/import/import_fixtures.h"
#include "tests/support/engine_test_support.h"
#include "tests/support/cli_support.h"
#include "tests/support/numpy_python.h"
#include "tests/support/scoped_environment.h"
#include "tests/support/test_hdf5_support.h"
#include "tests/support/vulkan_test_support.h"

namespace kpe {
namespace {

using kpe_test::CliRun;
using kpe_test::TempDir;
using kpe_test::slurp;

CliRun kpe(const TempDir& dir, const std::string& args) { return kpe_test::run_kpe(dir, args); }

int lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

CorpusData sample_corpus(int64_t sequences) { return corpus_data_of(synthetic_corpus({sequences, 20, 90, 17})); }

// A failed run: non-zero status, one line on stderr naming `mentions`, and
// the folder holding exactly the files it held before.
void expect_clean_failure(const TempDir& dir, const std::string& args, std::initializer_list<std::string> mentions) {
  const auto before = dir.entries();
  const CliRun run = kpe(dir, args);
  EXPECT_NE(run.status, 0) << args;
  EXPECT_EQ(lines(run.err), 1) << run.err;
  for (const std::string& m : mentions) EXPECT_NE(run.err.find(m), std::string::npos) << m << " not in " << run.err;
  EXPECT_EQ(dir.entries().size(), before.size()) << "files left behind by: " << args;
}

TEST(Cli, VersionAndHelp) {
  TempDir dir;
  const CliRun version = kpe(dir, "--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.out.find("kpe " KPE_VERSION), std::string::npos);
  for (const char* sub : {"extract", "verify", "info", "sample"}) {
    const CliRun help = kpe(dir, std::string(sub) + " --help");
    EXPECT_EQ(help.status, 0) << sub;
    EXPECT_NE(help.out.find("Usage"), std::string::npos) << sub;
  }
  EXPECT_NE(kpe(dir, "").status, 0);  // a subcommand is required
}

TEST(Cli, SampleExtractInfoRoundTrip) {
  TempDir dir;
  const std::string corpus = dir.file("sample.h5"), out = dir.file("kp.h5");
  ASSERT_EQ(kpe(dir, "sample -o " + corpus + " --sequences 12 --seed 4").status, 0);
  const CliRun extract = kpe(dir, "extract " + corpus + " -o " + out + " --device cpu --quiet");
  ASSERT_EQ(extract.status, 0) << extract.err;
  EXPECT_TRUE(extract.err.empty()) << extract.err;  // --quiet, and no terminal anyway
  const KpReader kp = KpReader::open(out);
  EXPECT_EQ(kp.sequences(), 12);
  EXPECT_EQ(kp.width(), kNumPhrases);
  EXPECT_EQ(kp.header().profile, "paper");
  EXPECT_EQ(kp.header().device, "cpu");
  const CliRun info = kpe(dir, "info " + out + " --json");
  EXPECT_EQ(info.status, 0);
  EXPECT_NE(info.out.find("\"kp\""), std::string::npos);
}

TEST(Cli, ExistingOutputNeedsForce) {
  TempDir dir;
  const std::string corpus = dir.file("c.h5"), out = dir.file("kp.h5");
  write_corpus(corpus, sample_corpus(3), false);
  { std::ofstream(out) << "precious user data"; }
  expect_clean_failure(dir, "extract " + corpus + " -o " + out + " --device cpu", {out, "--force"});
  EXPECT_EQ(slurp(out), "precious user data");
  EXPECT_EQ(kpe(dir, "extract " + corpus + " -o " + out + " --device cpu --force").status, 0);
  EXPECT_EQ(KpReader::open(out).sequences(), 3);
}

TEST(Cli, BadInputsFailCleanly) {
  TempDir dir;
  const std::string out = dir.file("kp.h5");
  expect_clean_failure(dir, "extract " + dir.file("missing.h5") + " -o " + out, {"missing.h5"});
  const std::string text = dir.file("notes.h5");
  { std::ofstream(text) << "not an HDF5 file"; }
  expect_clean_failure(dir, "extract " + text + " -o " + out, {text});

  CorpusData nan = sample_corpus(3);
  nan.joints[(nan.offsets[1] + 1) * kNumJoints * 3 + 5] = std::numeric_limits<float>::quiet_NaN();
  const std::string nan_path = dir.file("nan.h5");
  write_corpus(nan_path, nan, false);
  expect_clean_failure(dir, "extract " + nan_path + " -o " + out + " --device cpu",
                       {nan_path, "'" + nan.names[1] + "'", "non-finite"});

  // 2 frames at 60 fps resample to 1 frame at 30 fps: too short for KP.
  CorpusData fast = sample_corpus(2);
  fast.fps = 60;
  fast.joints.resize((fast.offsets[1] + 2) * kNumJoints * 3);
  fast.offsets = {0, fast.offsets[1], fast.offsets[1] + 2};
  const std::string fast_path = dir.file("fast.h5");
  write_corpus(fast_path, fast, false);
  expect_clean_failure(dir, "extract " + fast_path + " -o " + out + " --device cpu",
                       {fast_path, "'" + fast.names[1] + "'", "at least 2"});

  const std::string good = dir.file("good.h5");
  write_corpus(good, sample_corpus(2), false);
  expect_clean_failure(dir, "extract " + good + " -o " + out + " --device tpu", {"tpu"});
  expect_clean_failure(dir, "extract " + good + " -o " + out + " --device vulkan:99", {"vulkan"});
  expect_clean_failure(dir, "extract " + good + " -o " + dir.file("no/such/folder/kp.h5") + " --device cpu",
                       {"no/such/folder"});
}

TEST(Cli, VulkanAndCpuGiveTheSameClasses) {
  KPE_REQUIRE_VULKAN();
  TempDir dir;
  const std::string corpus = dir.file("c.h5"), cpu = dir.file("cpu.h5"), gpu = dir.file("gpu.h5");
  write_corpus(corpus, sample_corpus(40), false);
  ASSERT_EQ(kpe(dir, "extract " + corpus + " -o " + cpu + " --device cpu --indicators").status, 0);
  const CliRun run = kpe(dir, "extract " + corpus + " -o " + gpu + " --device vulkan --indicators");
  ASSERT_EQ(run.status, 0) << run.err;
  const KpReader a = KpReader::open(cpu), b = KpReader::open(gpu);
  ASSERT_EQ(a.frames(), b.frames());
  EXPECT_EQ(a.offsets(), b.offsets());
  EXPECT_EQ(a.names(), b.names());
  EXPECT_EQ(a.header().phrases, b.header().phrases);
  EXPECT_EQ(a.header().available, b.header().available);
  EXPECT_NE(b.header().device.find("vulkan"), std::string::npos);
  const KpComparison c =
      compare_kp(Catalog::get(Profile::paper), 1e-4, a.frames(), a.read_kp(0, a.frames()).data(),
                 a.read_indicators(0, a.frames()).data(), b.read_kp(0, b.frames()).data(),
                 b.read_indicators(0, b.frames()).data());
  EXPECT_TRUE(c.ok());

  const CliRun verify = kpe(dir, "verify " + corpus + " --quiet");
  EXPECT_EQ(verify.status, 0) << verify.out << verify.err;
  EXPECT_NE(verify.out.find("OK"), std::string::npos);
  for (const char* type : {"pp", "pdp", "prpp", "lop", "lap", "gvp"})
    EXPECT_NE(verify.out.find(std::string("\n") + type + " "), std::string::npos) << type;
  EXPECT_EQ(kpe(dir, "info --devices").status, 0);
}

TEST(Cli, OfficialProfileLabelsItsColumns) {
  TempDir dir;
  const std::string corpus = dir.file("c.h5"), out = dir.file("kp.h5");
  write_corpus(corpus, sample_corpus(2), false);
  ASSERT_EQ(kpe(dir, "extract " + corpus + " -o " + out + " --device cpu --profile official").status, 0);
  const KpReader kp = KpReader::open(out);
  EXPECT_EQ(kp.header().profile, "official");
  EXPECT_DOUBLE_EQ(kp.header().threshold, 1e-3);
  EXPECT_EQ(kp.header().phrases[389], "gvp:ud");
  EXPECT_EQ(kp.header().phrases[390], "gvp:rl");
  EXPECT_EQ(kp.header().phrases[391], "gvp:fb");
}

// Sequences at their own rates (/fps) go through extract's batches (16 MB of
// batches: many of them) as CorpusReader conforms each one, and `kpe info`
// shows the range of rates.
TEST(Cli, PerSequenceRatesAreExtractedAtTheirOwnRate) {
  TempDir dir;
  const std::string corpus = dir.file("rates.h5"), out = dir.file("kp.h5");
  CorpusData data = sample_corpus(200);
  const double rates[] = {30, 60, 20, 120, 24};
  for (size_t n = 0; n < data.names.size(); ++n) data.sequence_fps.push_back(rates[n % 5]);
  write_corpus(corpus, data, false);
  const CliRun extract = kpe(dir, "extract " + corpus + " -o " + out + " --device cpu --memory 16 --quiet");
  ASSERT_EQ(extract.status, 0) << extract.err;

  const CorpusReader reader = CorpusReader::open(corpus);
  std::vector<int64_t> offsets{0};
  for (size_t n = 0; n < data.names.size(); ++n) {
    const int64_t frames = data.offsets[n + 1] - data.offsets[n];
    offsets.push_back(offsets.back() + resampled_length(frames, rates[n % 5]));
  }
  const KpReader kp = KpReader::open(out);
  EXPECT_EQ(kp.offsets(), offsets);
  const MotionBatch motion = reader.read(0, reader.sequences(), kpe_test::test_pool());
  std::vector<int8_t> expected(static_cast<size_t>(motion.frames()) * kNumPhrases);
  CpuExtractor({Profile::paper, default_threshold(Profile::paper), {}}, kpe_test::test_pool())
      .extract(view_of(motion), {expected.data(), nullptr});
  EXPECT_EQ(kp.read_kp(0, kp.frames()), expected);

  const CliRun info = kpe(dir, "info " + corpus);
  EXPECT_EQ(info.status, 0);
  EXPECT_NE(info.out.find("20.0..120.0 fps per sequence"), std::string::npos) << info.out;
}

// Input errors (a truncated corpus) and output errors (an output folder that
// is a file) stay one line naming the file.
TEST(Cli, InputAndOutputErrorsAreOneLine) {
  TempDir dir;
  const std::string corpus = dir.file("c.h5");
  write_corpus(corpus, sample_corpus(60), false);
  const std::string truncated = dir.file("truncated.h5");
  std::filesystem::copy_file(corpus, truncated);
  std::filesystem::resize_file(truncated, std::filesystem::file_size(corpus) / 2);
  expect_clean_failure(dir, "extract " + truncated + " -o " + dir.file("kp.h5") + " --device cpu",
                       {truncated, "truncated"});
  expect_clean_failure(dir, "info " + truncated, {truncated});
  expect_clean_failure(dir, "extract " + corpus + " -o " + corpus + "/kp.h5 --device cpu",
                       {corpus + "/kp.h5", "not a folder"});
  expect_clean_failure(dir, "sample -o " + corpus + "/s.h5", {corpus + "/s.h5", "not a folder"});
}

TEST(Cli, ImportHelpNamesEveryOption) {
  TempDir dir;
  const CliRun help = kpe(dir, "import --help");
  EXPECT_EQ(help.status, 0);
  for (const char* option : {"--output", "--format", "--skeleton", "--map", "--body-model", "--texts", "--fps",
                             "--up-axis", "--units", "--scale", "--mean", "--std", "--strict", "--resume",
                             "--threads", "--force", "--quiet"})
    EXPECT_NE(help.out.find(option), std::string::npos) << option << " not in:\n" << help.out;
}

// Bad files are listed on stderr after the run (the guessed unit and the
// assumed up axis noted once each), the summary goes to stdout, and the corpus is one `kpe info` and
// `kpe extract` read; --strict turns the first bad file into a clean failure.
TEST(Cli, ImportSkipsBadFilesUnlessStrict) {
  TempDir dir;
  const std::filesystem::path src = dir.path() / "src";
  kpe_test::write_file(src / "a.bvh", kpe_test::synthetic_bvh());
  kpe_test::write_file(src / "b.bvh", kpe_test::synthetic_bvh());
  kpe_test::write_file(src / "c_truncated.bvh", kpe_test::synthetic_bvh(3));
  const std::string corpus = dir.file("c.h5");
  expect_clean_failure(dir, "import " + src.string() + " -o " + corpus + " --strict", {"c_truncated.bvh"});
  const CliRun run = kpe(dir, "import " + src.string() + " -o " + corpus + " --quiet");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("3 files, 2 sequences, 4 frames"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("files/s"), std::string::npos) << run.out;
  EXPECT_EQ(lines(run.err), 3) << run.err;
  EXPECT_NE(run.err.find("BVH units guessed as cm"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("kpe import: note: BVH files taken as y up (--up-axis sets it)\n"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("skipped " + (src / "c_truncated.bvh").string()), std::string::npos) << run.err;
  expect_clean_failure(dir, "import " + src.string() + " -o " + corpus, {corpus, "--force"});
  EXPECT_EQ(kpe(dir, "info " + corpus).status, 0);
  const CliRun extract = kpe(dir, "extract " + corpus + " -o " + dir.file("kp.h5") + " --device cpu --quiet");
  ASSERT_EQ(extract.status, 0) << extract.err;
  EXPECT_EQ(KpReader::open(dir.file("kp.h5")).names(), (std::vector<std::string>{"a", "b"}));
}

// The real recordings, imported and extracted as a user would: walks go
// their way (the global forward-velocity phrase) on most frames.
TEST(Cli, ImportedRecordingsExtractToWalksThatGoTheirWay) {
  const std::filesystem::path bvh = kpe_test::shared_dir() / "motion-samples" / "bvh";
  if (!std::filesystem::exists(bvh / "bandai-namco")) GTEST_SKIP() << "no " << bvh;
  TempDir dir;
  const std::string corpus = dir.file("c.h5"), out = dir.file("kp.h5");
  const CliRun run = kpe(dir, "import " + (bvh / "bandai-namco").string() + " " + (bvh / "cmu").string() +
                                  " -o " + corpus + " --quiet");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("177 files, 177 sequences"), std::string::npos) << run.out;
  const CliRun extract = kpe(dir, "extract " + corpus + " -o " + out + " --device cpu --quiet");
  ASSERT_EQ(extract.status, 0) << extract.err;
  const KpReader kp = KpReader::open(out);
  ASSERT_EQ(kp.sequences(), 177);
  const int fb = kpe_test::column(Profile::paper, "gvp:fb");
  int walks = 0;
  for (int64_t n = 0; n < kp.sequences(); ++n) {
    const std::string& name = kp.names()[n];
    const int direction = name.starts_with("dataset-1_walk_") ? 1 : name.starts_with("dataset-1_walk-back_") ? -1 : 0;
    if (direction == 0) continue;
    ++walks;
    const int64_t frames = kp.offsets()[n + 1] - kp.offsets()[n];
    const std::vector<int8_t> rows = kp.read_kp(kp.offsets()[n], frames);
    int64_t going = 0;
    for (int64_t t = 0; t < frames; ++t) going += rows[t * kp.width() + fb] == direction;
    EXPECT_GT(static_cast<double>(going) / frames, 0.6) << name;
  }
  EXPECT_GE(walks, 20);
}


// Every dataset and root attribute of two HDF5 files equal, through h5py.
constexpr const char* kSameHdf5Script = R"(import sys, h5py, numpy as np
def contents(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.__setitem__(n, o[()]) if isinstance(o, h5py.Dataset) else None)
        attrs = dict(f.attrs)
    return out, attrs
(a, aa), (b, ba) = contents(sys.argv[1]), contents(sys.argv[2])
assert sorted(a) == sorted(b), (sorted(a), sorted(b))
for k in a:
    assert a[k].dtype == b[k].dtype and a[k].shape == b[k].shape, (k, a[k].dtype, b[k].dtype, a[k].shape, b[k].shape)
    differ = [i for i in range(len(a[k])) if not np.array_equal(a[k][i], b[k][i])]
    assert not differ, (k, differ[:5], [(a[k][i], b[k][i]) for i in differ[:3]])
assert aa == ba, (aa, ba)
)";

// A real interruption: `kpe import --resume` killed with SIGKILL once its
// partial file records a checkpoint (every 50 files here), then resumed by a second
// run whose corpus equals that of one uninterrupted import. The files are
// ramps, not bodies: imported --no-sanity.
TEST(Cli, ImportResumesAfterAKill) {
  if (!kpe_test::has_numpy_python()) GTEST_SKIP() << "no " << kpe_test::kNumpyPython << " with NumPy";
  TempDir dir;
  constexpr int kFiles = 2000;
  for (int i = 0; i < kFiles; ++i) {
    std::vector<float> v;
    for (int k = 0; k < 3 * 17 * 3; ++k) v.push_back(0.001f * k + static_cast<float>(i));
    char name[24];
    std::snprintf(name, sizeof name, "m%04d.npy", i);
    kpe_test::write_file(dir.path() / "src" / name, kpe_test::npy_bytes<float>({3, 17, 3}, v));
  }
  const std::string src = dir.file("src"), corpus = dir.file("c.h5");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl(KPE_BINARY, KPE_BINARY, "import", src.c_str(), "-o", corpus.c_str(), "--resume", "--checkpoint-files", "50",
          "--threads", "1", "--quiet", "--no-sanity", static_cast<char*>(nullptr));
    _exit(127);
  }
  // The child runs in short slices and is stopped while its partial file is
  // read, so however busy the machine, it cannot finish between two looks;
  // it checkpoints every 50 files, so a record is written long before the
  // 2,000 are done.
  int64_t seen_done = 0;
  int status = 0;
  {
    // HDF5 1.10 refuses to open a file another process has open for writing
    // unless its file locking is off: off for these looks only, not for the
    // later tests of this binary.
    const kpe_test::ScopedEnvironment no_file_locking("HDF5_USE_FILE_LOCKING", "FALSE");
    for (;;) {
      usleep(200);
      kill(child, SIGSTOP);
      ASSERT_EQ(waitpid(child, &status, WUNTRACED), child);
      if (!WIFSTOPPED(status)) break;  // it ended
      try {
        const std::optional<ResumeRecord> record = read_resume_record(corpus);
        seen_done = record ? record->done : 0;
      } catch (const Error&) {
        // Stopped while a checkpoint was being written: look again later.
      }
      if (seen_done > 0) {
        kill(child, SIGKILL);
        ASSERT_EQ(waitpid(child, &status, 0), child);
        break;
      }
      kill(child, SIGCONT);
    }
  }
  const std::optional<ResumeRecord> record = read_resume_record(corpus);
  ASSERT_TRUE(record);
  EXPECT_GE(record->done, seen_done);
  EXPECT_LT(record->done, kFiles);
  // Killed inside a later checkpoint, the partial file may hold more
  // sequences than its record counts (the datasets grow before the record
  // is rewritten); the resume cuts them back.
  EXPECT_GE(CorpusReader::open(partial_path(corpus)).sequences(), record->done);

  const CliRun resumed = kpe(dir, "import " + src + " -o " + corpus + " --resume --quiet --no-sanity");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resumed after " + std::to_string(record->done) + " files done"), std::string::npos)
      << resumed.err;
  EXPECT_NE(resumed.out.find(std::to_string(kFiles) + " files, " + std::to_string(kFiles) + " sequences"),
            std::string::npos) << resumed.out;
  EXPECT_FALSE(std::filesystem::exists(partial_path(corpus)));
  const CliRun whole = kpe(dir, "import " + src + " -o " + dir.file("whole.h5") + " --quiet --no-sanity");
  ASSERT_EQ(whole.status, 0) << whole.err;
  kpe_test::run_numpy_script(dir.path(), kSameHdf5Script, corpus + " " + dir.file("whole.h5"));
}

// A partial file of another import: one line naming it and what differs,
// exit 1, the file untouched; without --resume it is mentioned and kept.
TEST(Cli, ImportResumeRefusesAnotherImportsPartialFile) {
  TempDir dir;
  kpe_test::write_file(dir.path() / "src" / "a.bvh", kpe_test::synthetic_bvh());
  const std::string src = dir.file("src"), corpus = dir.file("c.h5");
  CorpusWriter::create_resumable(corpus, {"kp15", 15}, false, {"format npy"});
  const std::string before = slurp(partial_path(corpus));
  expect_clean_failure(dir, "import " + src + " -o " + corpus + " --resume",
                       {partial_path(corpus), "another import", "format npy", "format auto"});
  EXPECT_EQ(kpe(dir, "import " + src + " -o " + corpus + " --resume").status, 1);
  EXPECT_EQ(slurp(partial_path(corpus)), before);
  const CliRun plain = kpe(dir, "import " + src + " -o " + corpus + " --quiet");
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_NE(plain.err.find(partial_path(corpus) + ": partial file of an interrupted import left as it is"),
            std::string::npos) << plain.err;
  EXPECT_EQ(slurp(partial_path(corpus)), before);
  ASSERT_EQ(kpe(dir, "import " + src + " -o " + corpus + " --quiet --force").status, 0);
  EXPECT_FALSE(std::filesystem::exists(partial_path(corpus)));
}

}  // namespace
}  // namespace kpe
