// The commands a newcomer's mistakes lead to: a motion file given where a
// corpus belongs says that `kpe import` makes one; `sample -q` is taken as
// every bulk command takes it; `kpe info --names` lists a file's sequence
// names (what describe --name takes), in file order, escaped, across slices,
// for corpora and KP files alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "engine/base/shown_text.h"
#include "engine/motion/joints.h"
#include "engine/motion/synthetic_motion.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/name_listing.h"
#include "tests/host/import/import_fixtures.h"
#include "tests/support/cli_support.h"
#include "tests/support/error_message.h"
#include "tests/support/peak_memory_support.h"
#include "tests/support/terminal_run.h"
#include "tests/support/test_hdf5_support.h"

namespace {

using kpe_test::CliRun;
using kpe_test::TempDir;

CliRun kpe(const TempDir& dir, const std::string& args) { return kpe_test::run_kpe(dir, args); }

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// extract (and every command reading a corpus) given a motion file: one
// line naming it, saying how to make a corpus of it, nothing written.
TEST(CliGuidance, AMotionFileWhereACorpusBelongsPointsToImport) {
  TempDir dir;
  for (const std::string name : {"clip.bvh", "Walk.NPZ", "joints.npy"}) {
    const std::string clip = dir.file(name);
    kpe_test::write_file(clip, "HIERARCHY\nROOT Hips\n");
    const auto before = dir.entries();
    for (const std::string& args : {"extract " + clip + " -o " + dir.file("kp.h5") + " -q", "describe " + clip,
                                    "kpg eval --motions " + clip}) {
      const CliRun run = kpe(dir, args);
      EXPECT_EQ(run.status, 1) << args;
      kpe_test::expect_one_clean_line(run.err);
      EXPECT_TRUE(has(run.err, clip + ": not an HDF5 file but a motion file: `kpe import " + clip +
                                   " -o CORPUS.h5` makes a motion corpus of it"))
          << run.err;
    }
    EXPECT_EQ(dir.entries().size(), before.size()) << "output left behind";
  }
  // Other files are not HDF5, and no more.
  const std::string text = dir.file("notes.txt");
  kpe_test::write_file(text, "not a corpus\n");
  const CliRun run = kpe(dir, "extract " + text + " -o " + dir.file("kp.h5") + " -q");
  EXPECT_EQ(run.status, 1);
  EXPECT_EQ(run.err, "kpe: " + text + ": not an HDF5 file\n");
}

// sample has a bar on a terminal like the other bulk commands, and -q,
// which the docs' habit of passing it to every command leads to.
TEST(CliGuidance, SampleDrawsABarAndTakesQuiet) {
  TempDir dir;
  const CliRun bar = kpe_test::run_kpe_on_terminal(dir, "sample -o " + dir.file("a.h5") + " --sequences 3 --seed 2");
  ASSERT_EQ(bar.status, 0) << bar.err;
  EXPECT_TRUE(has(bar.err, "\rsample [")) << bar.err;
  const int64_t frames = kpe::synthetic_corpus_frames({3, 30, 300, 2});
  EXPECT_TRUE(has(bar.err, std::to_string(frames) + "/" + std::to_string(frames) + " frames")) << bar.err;
  const CliRun quiet = kpe_test::run_kpe_on_terminal(dir, "sample -o " + dir.file("b.h5") + " --sequences 3 --seed 2 -q");
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
}

// Every name, one a line, escaped as in error lines; a corpus and its KP
// file list the same.
TEST(CliGuidance, InfoNamesListsEveryNameOfACorpusAndAKpFile) {
  TempDir dir;
  kpe::CorpusData data = kpe::corpus_data_of(kpe::synthetic_corpus({4, 20, 30, 3}));
  data.names = {"bandai-namco/dataset-1_kick_normal_001", "two\nlines", "esc\x1b[2J", "caf\xc3\xa9 'quoted'"};
  const std::string corpus = dir.file("c.h5"), kp = dir.file("kp.h5");
  kpe::write_corpus(corpus, data, false);
  const CliRun listed = kpe(dir, "info --names " + corpus);
  ASSERT_EQ(listed.status, 0) << listed.err;
  EXPECT_EQ(listed.err, "");
  std::vector<std::string> expected;
  for (const std::string& name : data.names) expected.push_back(kpe::one_line(name));
  EXPECT_EQ(lines_of(listed.out), expected);
  EXPECT_EQ(expected[1], "two\\nlines");
  ASSERT_EQ(kpe(dir, "extract " + corpus + " -o " + kp + " --device cpu -q").status, 0);
  EXPECT_EQ(kpe(dir, "info --names " + kp).out, listed.out);
  // Not a corpus or KP file: one line, nothing on stdout.
  const std::string other = dir.file("other.h5");
  {
    kpe::Hdf5Lock lock;
    const kpe::H5Handle file(H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    kpe::write_string_dataset(file.get(), "names", std::vector<std::string>{"x"}, other);
  }
  const CliRun refused = kpe(dir, "info --names " + other);
  EXPECT_EQ(refused.status, 1);
  EXPECT_EQ(refused.out, "");
  kpe_test::expect_one_clean_line(refused.err);
  EXPECT_TRUE(has(refused.err, other + ": neither a motion corpus nor a KP file")) << refused.err;
}

// A corpus of `names`, 2 frames each, that stores no frame: its names are
// most of the file.
void write_corpus_of_names(const std::string& corpus, const std::vector<std::string>& names) {
  kpe_test::write_unwritten_corpus(corpus, 2 * static_cast<int64_t>(names.size()), "", names);
}

// More names than one slice holds come out whole and in order.
TEST(CliGuidance, InfoNamesReadsSliceAfterSlice) {
  TempDir dir;
  std::vector<std::string> names;
  for (int64_t n = 0; n < kpe::kNamesPerSlice * 2 + 17; ++n) names.push_back("seq/" + std::to_string(n));
  const std::string corpus = dir.file("many.h5");
  write_corpus_of_names(corpus, names);
  const CliRun listed = kpe(dir, "info --names " + corpus);
  ASSERT_EQ(listed.status, 0) << listed.err;
  EXPECT_EQ(lines_of(listed.out), names);
}

// The names are streamed: 200,000 names of 100 bytes (20 MB of them, more
// held as strings) cost `info --names` under two thirds of what `info`, which
// reads them whole, costs (measured: 38 MiB against 79, and 62 when the
// probe kept the names for it; with 2 M names, 24 MiB in kpe itself
// against 292).
TEST(CliGuidance, InfoNamesHoldsASliceNotEveryName) {
  TempDir dir;
  std::vector<std::string> names;
  for (int n = 0; n < 200000; ++n) names.push_back("dataset/" + std::to_string(100000000 + n) + std::string(83, 'x'));
  const std::string corpus = dir.file("long.h5");
  write_corpus_of_names(corpus, names);
  names = {};
  const int64_t listing = kpe_test::peak_rss_of_kpe({"info", "--names", corpus});
  const int64_t whole = kpe_test::peak_rss_of_kpe({"info", corpus});
  EXPECT_LT(listing * 3, whole * 2)
      << "info --names " << (listing >> 20) << " MiB, info " << (whole >> 20) << " MiB";
}

}  // namespace
