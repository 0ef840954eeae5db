// kpe's outputs and text inputs under attack: text inputs that never end
// (/proc files), a prompt file of a million empty lines, a KP file whose one
// sequence flickers into millions of runs, file content that would drive the
// terminal or break the SVG, KP files whose rate or classes are nonsense,
// and two outputs given one path. Each run: its exit status, one clean error
// line naming the file and the item, nothing left behind, and peak memory or
// time within a bound where the item is about them.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/kpg/prompt_generation.h"
#include "engine/motion/synthetic_motion.h"
#include "host/cli/fatal_signals.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/live_temp_files.h"
#include "tests/support/cli_support.h"
#include "tests/support/error_message.h"
#include "tests/support/peak_memory_support.h"

namespace kpe {
namespace {

using kpe_test::CliRun;
using kpe_test::MeasuredRun;
using kpe_test::TempDir;
using kpe_test::expect_one_clean_line;
using kpe_test::measured_kpe_run;
using namespace std::string_literals;

// What a run may use before it is stopped, so that a regression fails an
// allocation instead of exhausting the machine. A hang is caught by the
// ctest timeout (tests/CMakeLists.txt), as test_cli_inputs catches a FIFO.
constexpr int64_t kAddressSpaceLimit = int64_t{4} << 30;
const std::string kAddressSpaceUlimit = "ulimit -v " + std::to_string(kAddressSpaceLimit >> 10);

// A measured run (peak_memory_support.h) with its stderr.
struct RunWithErrors {
  MeasuredRun run;
  std::string err;
};

RunWithErrors measured_with_errors(const std::vector<std::string>& args) {
  MeasuredRun run = measured_kpe_run(args, kAddressSpaceLimit);
  std::string err = std::move(run.err);
  return {std::move(run), std::move(err)};
}

// Synthetic walkers whose /texts are generated prompts, named `names`.
void write_prompted_corpus(const std::string& path, const std::vector<std::string>& names) {
  CorpusData data = corpus_data_of(synthetic_corpus({static_cast<int64_t>(names.size()), 30, 60, 5}));
  data.names = names;
  data.texts.clear();
  const std::vector<Prompt> prompts = generate_prompts({.seed = 3});
  for (size_t n = 0; n < names.size(); ++n)
    data.texts.push_back(prompt_text(prompts[(n * 97) % prompts.size()], Catalog::get(Profile::paper)));
  write_corpus(path, data, false);
}

// A KP file (kpe's layout) of one sequence per name, `frames` frames each,
// of `kp` classes ([names * frames, P]; all 0 when empty).
void write_kp_file(const std::string& path, const std::vector<std::string>& names, int64_t frames,
                   std::vector<int8_t> kp = {}, KpFileHeader header = kpe_test::kp_header(KpCompression::none, false)) {
  const int64_t rows = frames * static_cast<int64_t>(names.size());
  if (kp.empty()) kp.assign(static_cast<size_t>(rows) * header.phrases.size(), 0);
  std::vector<int64_t> offsets{0};
  for (size_t n = 0; n < names.size(); ++n) offsets.push_back(offsets.back() + frames);
  KpWriter writer(path, header, false, kpe_test::test_pool());
  writer.append(kp.data(), nullptr, rows, offsets, names);
  writer.commit();
}

void set_fps(const std::string& path, double fps) {
  Hdf5Lock lock;
  const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  ASSERT_GE(H5Adelete(file.get(), "fps"), 0);
  write_double_attribute(file.get(), "fps", fps, path);
}

// `kpe ARGS` run in `dir` fails: non-zero status within the time bound, one
// clean line holding each of `shown`, and the folder as it was.
std::string expect_fails(const TempDir& dir, const std::vector<std::string>& args,
                         std::initializer_list<std::string> shown) {
  const auto before = dir.entries();
  const auto [run, err] = measured_with_errors(args);
  EXPECT_NE(run.status, -1) << "killed by a signal";
  EXPECT_NE(run.status, 0);
  expect_one_clean_line(err);
  for (const std::string& s : shown) EXPECT_NE(err.find(s), std::string::npos) << s << " not in " << err;
  EXPECT_EQ(dir.entries().size(), before.size()) << "output left behind";
  return err;
}

// Every byte of `text` printable on a terminal: no control but the newline,
// so no escape sequence, no carriage return, no bell.
void expect_no_controls(const std::string& text) {
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    ASSERT_FALSE((byte < 0x20 && byte != '\n') || byte == 0x7f) << "control byte " << int{byte} << " in: " << text;
  }
  // C1 controls (CSI is U+009B) and the right-to-left override, in UTF-8.
  EXPECT_EQ(text.find("\xc2\x9b"), std::string::npos) << text;
  EXPECT_EQ(text.find("\xe2\x80\xae"), std::string::npos) << text;
}

// ---------- item: text inputs that never end ----------

// /proc files are "regular files" of size 0: /proc/kmsg blocks (read as
// root), /proc/self/status is generated. Each text input refuses them, and
// so does import of a motion file of any format and of a .npy beside it
// (MDM's and HumanML3D's readers hung on /proc/kmsg too).
TEST(CliHostileOutputs, ProcFilesAsTextInputsAreRefusedWithoutHanging) {
  TempDir dir;
  const std::string corpus = dir.file("c.h5");
  write_prompted_corpus(corpus, {"a", "b"});
  kpe_test::write_text_file(dir.file("walk.bvh"), "not read");
  kpe_test::write_text_file(dir.file("vecs.npy"), "not read");
  std::vector<std::string> procs{"/proc/self/status"};
  if (std::filesystem::exists("/proc/kmsg")) procs.push_back("/proc/kmsg");
  for (const std::string& proc : procs) {
    SCOPED_TRACE(proc);
    expect_fails(dir, {"kpg", "eval", "--motions", corpus, "--prompts", proc, "--device", "cpu", "-o", dir.file("r.json")},
                 {proc + ": is a /proc file (made as it is read, not stored)"});
    expect_fails(dir, {"import", dir.file("walk.bvh"), "-o", dir.file("i.h5"), "-q", "--texts", proc},
                 {proc + ": is a /proc file (made as it is read, not stored)"});
    expect_fails(dir, {"import", dir.file("walk.bvh"), "-o", dir.file("i.h5"), "-q", "--map", proc},
                 {proc + ": is a /proc file (made as it is read, not stored)"});
    expect_fails(dir, {"import", dir.file("vecs.npy"), "-o", dir.file("i.h5"), "-q", "--format", "humanml3d-vecs",
                       "--mean", proc, "--std", proc},
                 {proc + ": is a /proc file (made as it is read, not stored)"});
    for (const char* format : {"bvh", "mdm", "humanml3d", "npy"})
      expect_fails(dir, {"import", proc, "-o", dir.file("i.h5"), "-q", "--format", format},
                   {proc + ": is a /proc file (made as it is read, not stored)"});
  }
}

TEST(CliHostileOutputs, PromptFileOverItsLimitIsRefused) {
  TempDir dir;
  const std::string corpus = dir.file("c.h5");
  write_prompted_corpus(corpus, {"rep0/0"});
  const std::string prompts = dir.file("big.txt");
  kpe_test::write_text_file(prompts, "");
  std::filesystem::resize_file(prompts, uint64_t{257} << 20);  // sparse: no disk taken
  expect_fails(dir, {"kpg", "eval", "--motions", corpus, "--prompts", prompts, "--device", "cpu"},
               {prompts + ": is 257 MiB; a prompt file is at most 256 MiB"});
}

// ---------- item: kpg eval of replications x a file of empty lines ----------

// 300 replications of one motion each against a million empty lines: a
// table of lines per replication took 300 x 4 MB, and a string per line 32 MB
// more; the check now costs what the corpus holds. The run fails (each
// replication misses lines), in bounded memory.
TEST(CliHostileOutputs, KpgEvalOfAMillionEmptyLinesStaysSmall) {
  TempDir dir;
  const std::string corpus = dir.file("c.h5"), prompts = dir.file("empty.txt");
  std::vector<std::string> names;
  for (int r = 0; r < 300; ++r) names.push_back("rep" + std::to_string(r) + "/0");
  write_prompted_corpus(corpus, names);
  kpe_test::write_text_file(prompts, std::string(1'000'000, '\n'));
  const auto before = dir.entries();
  const auto [run, err] = measured_with_errors({"kpg", "eval", "--motions", corpus, "--prompts", prompts, "--device",
                                                "cpu", "--memory", "16", "-q", "-o", dir.file("r.json")});
  EXPECT_EQ(run.status, 1) << err;
  expect_one_clean_line(err);
  EXPECT_NE(err.find(corpus + ": replication 0 has 0 motions for line 1 of " + prompts), std::string::npos) << err;
  EXPECT_EQ(dir.entries().size(), before.size()) << "output left behind";
  EXPECT_LT(run.peak_rss, kpe_test::kFixedOverheadBytes + (int64_t{32} << 20))
      << "peak " << (run.peak_rss >> 20) << " MiB";
}

// ---------- item: describe of a sequence that flickers ----------

// Every column +1 for 8 frames, then -1 for 8: a run per 8 frames per
// column, 19.5 million runs in 400,000 frames (a file of a few MB). Kept
// whole they took gigabytes; at --memory 16 the description keeps 43,690
// runs (16 MiB / 384 B), stops where they are reached and says so, and so
// does the SVG timeline with its cells, in bounded memory.
class FlickeringKpFile : public ::testing::Test {
 protected:
  static constexpr int64_t kFrames = 400'000;
  void SetUp() override {
    std::vector<int8_t> chunk(static_cast<size_t>(kKpChunkFrames) * kNumPhrases);
    for (int64_t row = 0; row < kKpChunkFrames; ++row)
      std::fill_n(chunk.begin() + row * kNumPhrases, kNumPhrases, static_cast<int8_t>((row / 8) % 2 ? -1 : 1));
    kpe_test::write_constant_kp_file(path, kFrames, chunk);
  }
  int64_t budget() const { return (int64_t{16} << 20) * 2 + kpe_test::kFixedOverheadBytes + (int64_t{16} << 20); }

  TempDir dir;
  std::string path = dir.file("flicker.kp.h5");
};

TEST_F(FlickeringKpFile, DescribeJsonKeepsWhatMemoryAllows) {
  const auto [run, err] = measured_with_errors({"describe", path, "--json", "--criterion", "sign", "--memory", "16"});
  ASSERT_EQ(run.status, 0) << err;
  EXPECT_EQ(err, "");
  EXPECT_LT(run.peak_rss, budget()) << "peak " << (run.peak_rss >> 20) << " MiB";
  // The output itself, from a second run (a measured run's stdout is discarded).
  const CliRun json = kpe_test::run_kpe(dir, "describe " + path + " --json --criterion sign --memory 16", kAddressSpaceUlimit);
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j.size(), 1u);
  const int64_t max_runs = (int64_t{16} << 20) / 384;
  EXPECT_EQ(j[0]["frames"], kFrames);
  EXPECT_EQ(j[0]["max_runs"], max_runs);
  const int64_t described = j[0]["described_frames"];
  EXPECT_GT(described, 0);
  EXPECT_LT(described, kFrames);
  EXPECT_GE(j[0]["runs"].size(), static_cast<size_t>(max_runs));
  EXPECT_LE(j[0]["runs"].size(), static_cast<size_t>(max_runs + kNumPhrases));
  for (const auto& r : j[0]["runs"]) ASSERT_LT(r["frames"][1].get<int64_t>(), described);
}

TEST_F(FlickeringKpFile, SvgTimelineKeepsWhatMemoryAllows) {
  const std::string svg = dir.file("t.svg");
  const auto [run, err] = measured_with_errors({"describe", path, "--svg", svg, "--criterion", "sign", "--memory", "16"});
  ASSERT_EQ(run.status, 0) << err;
  EXPECT_LT(run.peak_rss, budget()) << "peak " << (run.peak_rss >> 20) << " MiB";
  const std::string text = kpe_test::read_file_bytes(svg);
  EXPECT_NE(text.find(" Drawn up to frame "), std::string::npos);
  EXPECT_NE(text.find(": at most 43690 cells are kept."), std::string::npos);
}

TEST_F(FlickeringKpFile, DescribeTextSaysWhereItStops) {
  const auto [run, err] = measured_with_errors({"describe", path, "--criterion", "sign", "--memory", "16"});
  ASSERT_EQ(run.status, 0) << err;
  EXPECT_LT(run.peak_rss, budget()) << "peak " << (run.peak_rss >> 20) << " MiB";
  const CliRun described = kpe_test::run_kpe(dir, "describe " + path + " --criterion sign --memory 16", kAddressSpaceUlimit);
  ASSERT_EQ(described.status, 0) << described.err;
  const std::string& text = described.out;
  const size_t last = text.rfind('\n', text.size() - 2);
  EXPECT_EQ(text.substr(last + 1, 23), "(described up to frame ") << text.substr(last + 1);
  EXPECT_NE(text.find(" of 400000: at most 43690 runs are kept per sequence)\n"), std::string::npos);
}

// ---------- item: file content on stdout and in the SVG ----------

const std::vector<std::string> kHostileNames{
    "title\x1b]0;pwned\x07", "clear\x1b[2J", "forged\nFAKE LINE: accuracy 100%", "ctl\x01\x7f",
    "csi\xc2\x9b" "2J", "rlo\xe2\x80\xae" "txt.exe", "cr\rback"};

TEST(CliHostileOutputs, DescribeEscapesNamesOnStdout) {
  TempDir dir;
  const std::string kp = dir.file("names.kp.h5");
  write_kp_file(kp, kHostileNames, 40);
  const CliRun text = kpe_test::run_kpe(dir, "describe " + kp);
  ASSERT_EQ(text.status, 0) << text.err;
  expect_no_controls(text.out);
  EXPECT_EQ(text.out.find("\nFAKE LINE"), std::string::npos);
  EXPECT_NE(text.out.find("forged\\nFAKE LINE: accuracy 100% (40 frames)"), std::string::npos) << text.out;
  const CliRun json = kpe_test::run_kpe(dir, "describe " + kp + " --json");
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j.size(), kHostileNames.size());
  for (size_t n = 0; n < kHostileNames.size(); ++n) EXPECT_EQ(j[n]["name"], kHostileNames[n]);
}

TEST(CliHostileOutputs, InfoEscapesFileContentOnStdout) {
  TempDir dir;
  const std::string kp = dir.file("attrs.kp.h5");
  KpFileHeader header = kpe_test::kp_header(KpCompression::none, false);
  header.source = "src\x1b]0;pwned\x07";
  header.device = "dev\nFAKE LINE: accuracy 100%";
  header.skeleton = "smpl";
  write_kp_file(kp, {"a"}, 10, {}, header);
  const CliRun text = kpe_test::run_kpe(dir, "info " + kp);
  ASSERT_EQ(text.status, 0) << text.err;
  expect_no_controls(text.out);
  EXPECT_EQ(text.out.find("\nFAKE LINE"), std::string::npos) << text.out;
  const CliRun json = kpe_test::run_kpe(dir, "info " + kp + " --json");
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_EQ(nlohmann::json::parse(json.out)["summary"]["source"], header.source);
}

// A 13 KB corpus, a byte flip of a small one found by tools/fuzz_inputs.py
// (kind corpus, seed 1): its attributes open by name, but walking them with
// H5Aiterate2 fails and then frees a half-built table, which crashed
// libhdf5 inside `kpe info` on one machine and listed no attributes on
// another. The probe now refuses a file whose attribute walk fails, and the
// listing runs contained: one line, exit 1, on every machine.
TEST(CliHostileOutputs, InfoOfAFileWhoseAttributeWalkCrashesTheLibraryIsOneLine) {
  TempDir dir;
  const std::string path = std::string(KPE_HDF5_FIXTURES) + "/attribute-walk-crash.h5";
  for (const std::string json : {"", " --json"}) {
    const CliRun run = kpe_test::run_kpe(dir, "info " + path + json);
    EXPECT_EQ(run.status, 1) << run.err;
    expect_one_clean_line(run.err);
    EXPECT_NE(run.err.find(path + ": damaged HDF5 file"), std::string::npos) << run.err;
    EXPECT_TRUE(run.out.empty()) << run.out;
  }
}

TEST(CliHostileOutputs, SvgOfAHostileNameIsWellFormedXml) {
  if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3 to parse the SVG";
  TempDir dir;
  const std::string kp = dir.file("one.kp.h5"), svg = dir.file("t.svg");
  const std::string name = "ctl\x01\x1b[2J<&>\"\xef\xbf\xbf end";
  write_kp_file(kp, {name}, 40, kpe_test::kp_classes(40, kNumPhrases, 7));
  const CliRun run = kpe_test::run_kpe(dir, "describe " + kp + " --svg " + svg);
  ASSERT_EQ(run.status, 0) << run.err;
  // The title, as an XML parser reads it, printed as JSON.
  const std::string title = kpe_test::run_python(
      "/usr/bin/python3", dir,
      "import json, sys, xml.etree.ElementTree as E\n"
      "print(json.dumps(E.parse(sys.argv[1]).getroot().find('{http://www.w3.org/2000/svg}text').text))\n",
      svg);
  ASSERT_FALSE(title.empty()) << "the SVG does not parse as XML";
  EXPECT_EQ(nlohmann::json::parse(title), "ctl\ufffd\ufffd[2J<&>\"\ufffd end"s);
}

TEST(CliHostileOutputs, KpgEvalCsvQuotesNamesThatHoldSeparators) {
  if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3 to read the CSV";
  TempDir dir;
  const std::string corpus = dir.file("c.h5"), csv = dir.file("r.csv");
  const std::vector<std::string> names{"cr\rname", "comma,name", "quote\"name", "plain"};
  write_prompted_corpus(corpus, names);
  const CliRun run = kpe_test::run_kpe(dir, "kpg eval --motions " + corpus + " --device cpu -q --csv " + csv);
  ASSERT_EQ(run.status, 0) << run.err;
  expect_no_controls(run.out);
  // The first column as Python's csv module reads it back, as JSON.
  const std::string read_back = kpe_test::run_python(
      "/usr/bin/python3", dir,
      "import csv, json, sys\n"
      "print(json.dumps([r[0] for r in list(csv.reader(open(sys.argv[1], newline='')))[1:]]))\n",
      csv);
  EXPECT_EQ(nlohmann::json::parse(read_back), names);
}

// ---------- item: a KP file's rate and classes ----------

TEST(CliHostileOutputs, KpFileRatesOutOfRangeAreRefused) {
  TempDir dir;
  const std::string kp = dir.file("rate.kp.h5");
  write_kp_file(kp, {"a"}, 40, kpe_test::kp_classes(40, kNumPhrases, 3));
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [fps, shown] : std::vector<std::pair<double, std::string>>{
           {std::nan(""), "nan"}, {0.0, "0"}, {-30.0, "-30"}, {1e-7, "1e-07"}, {inf, "inf"}, {2e4, "20000"}}) {
    SCOPED_TRACE(shown);
    set_fps(kp, fps);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"describe", kp}, {"describe", kp, "--svg", dir.file("t.svg")}})
      expect_fails(dir, args,
                   {kp + ": attribute 'fps' is " + shown + "; a KP file's rate must be from 0.001 to 10000 fps"});
  }
}

TEST(CliHostileOutputs, KpValuesThatAreNotClassesAreRefused) {
  TempDir dir;
  for (const int8_t bad : {int8_t{5}, int8_t{-2}, int8_t{-128}}) {
    SCOPED_TRACE(int{bad});
    const std::string kp = dir.file("bad" + std::to_string(bad) + ".kp.h5");
    std::vector<int8_t> classes = kpe_test::kp_classes(80, kNumPhrases, 5);
    classes[static_cast<size_t>(67) * kNumPhrases + 3] = bad;  // sequence "b", its frame 27
    write_kp_file(kp, {"a", "b"}, 40, classes);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"describe", kp}, {"describe", kp, "--json"}})
      expect_fails(dir, args,
                   {kp + ": dataset '/kp' row 67 column 3: value " + std::to_string(bad) +
                    " is not a class (-1, 0 or 1)"});
  }
}

// ---------- item: two outputs with one path ----------

TEST(CliHostileOutputs, KpgEvalRefusesTwoOutputsWithOnePath) {
  TempDir dir;
  const std::string corpus = dir.file("c.h5");
  write_prompted_corpus(corpus, {"a", "b"});
  std::filesystem::create_directory(dir.path() / "sub");
  const std::string json = dir.file("r.json");
  const std::string same_spellings[] = {json, (dir.path() / "." / "r.json").string(),
                                        (dir.path() / "sub" / ".." / "r.json").string()};
  for (const std::string& other : same_spellings)
    for (const char* option : {"--csv", "--markdown"}) {
      SCOPED_TRACE(other + " " + option);
      expect_fails(dir, {"kpg", "eval", "--motions", corpus, "--device", "cpu", "-o", json, option, other, "--force"},
                   {std::string(option) + " " + other + ": is also the output of -o (" + json +
                    "); each output needs a file of its own"});
    }
  // An existing file, and a symbolic link to it: the file is not touched.
  kpe_test::write_text_file(json, "kept");
  std::filesystem::create_symlink(json, dir.file("link.json"));
  expect_fails(dir, {"kpg", "eval", "--motions", corpus, "--device", "cpu", "--csv", json, "--markdown",
                     dir.file("link.json"), "--force"},
               {"--markdown " + dir.file("link.json") + ": is also the output of --csv (" + json + ")"});
  EXPECT_EQ(kpe_test::read_file_bytes(json), "kept");
}

// ---------- item: an exception that reaches std::terminate ----------

// std::bad_alloc thrown where no exception may pass (here a noexcept
// function; in describe it was a JSON tree's destructor, which allocates)
// gave terminate's two lines and an abort. kpe's handler: one line, the
// temporary outputs removed, status 1.
void throw_bad_alloc() { throw std::bad_alloc(); }
void (*volatile allocation)() = throw_bad_alloc;  // volatile: the compiler cannot see that it throws
void allocate_where_nothing_may_throw() noexcept { allocation(); }

TEST(CliHostileOutputs, AnUncaughtBadAllocIsOneLine) {
  TempDir dir;
  const std::string temp = dir.file(".out.h5.tmp"), err = dir.file("stderr.txt");
  kpe_test::write_text_file(temp, "partial");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::freopen(err.c_str(), "w", stderr);
    const LiveTempFile live(temp);
    cli::one_line_on_terminate();
    allocate_where_nothing_may_throw();
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_EQ(kpe_test::read_file_bytes(err), "kpe: out of memory (std::bad_alloc)\n");
  EXPECT_FALSE(std::filesystem::exists(temp)) << "the temporary output was left behind";
}

}  // namespace
}  // namespace kpe
