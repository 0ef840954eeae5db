// `kpe import` on crafted MDM pickles and captions: a file of bytes to a
// few megabytes that declares a huge array, is megabytes of opcodes that each
// make an object, or references one caption from every sample, is refused
// with one line naming the file (and the sample), leaves nothing behind and
// costs memory bounded by what it holds; a caption that is not UTF-8, holds
// a NUL byte or passes the caption limit is refused at import, in a pickle
// and in a caption file alike.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "engine/base/corpus_text.h"
#include "engine/io/pickle.h"
#include "tests/host/cli/hostile_input_support.h"
#include "tests/host/import/import_fixtures.h"
#include "tests/support/peak_memory_support.h"
#include "tests/support/pickle_bytes.h"

namespace kpe {
namespace {

using kpe_test::MdmPickle;
using kpe_test::TempDir;
using namespace std::string_literals;

// What importing a pickle of `file_bytes` may cost: kpe's fixed overhead,
// the file read whole, and what the reader may hold for it. The crafted
// files below took 2-4 GB.
int64_t pickle_import_budget(size_t file_bytes) {
  return kpe_test::kFixedOverheadBytes + static_cast<int64_t>(file_bytes + pickle_memory_bound(file_bytes));
}

// `kpe import` of the file `name` holding `bytes` (and the files `beside`
// it) is refused as expect_import_fails checks, naming `named` (the file by
// default), under `peak_budget` (by default pickle_import_budget of the file).
void expect_import_refused(const std::string& name, const std::string& bytes,
                           std::initializer_list<std::string> shown, int64_t peak_budget = 0,
                           const std::vector<std::pair<std::string, std::string>>& beside = {},
                           const std::string& named = "") {
  kpe_test::expect_import_fails(name, bytes, shown, "", peak_budget > 0 ? peak_budget : pickle_import_budget(bytes.size()),
                                beside, named);
}

// 584 bytes whose motion declares [1, 22, 3, 2^22] in Fortran order with 12
// bytes of data: the reorder's positions (2.2 GB) were sized from the shape
// before the data was counted.
TEST(CliHostilePickles, HugeFortranShapeIsRefusedBeforeAllocating) {
  MdmPickle results;
  results.samples = 1;
  results.frames = int64_t{1} << 22;
  results.fortran = true;
  results.explicit_motion_data = true;
  results.motion_data = std::string(12, '\0');
  const std::string file = kpe_test::object_npy(results.pickle());
  EXPECT_LT(file.size(), 1024u);
  expect_import_refused("results.npy", file, {"12 data bytes for 276824064 elements of 4 bytes"});
}

// 20 MB of NONE opcodes: every one made an object of a few hundred bytes
// (4 GB). What the reader holds is bounded by the file's size
// (pickle_memory_bound: 56 MB here).
TEST(CliHostilePickles, TwentyMegabytesOfNoneOpcodesAreRefusedInBoundedMemory) {
  const std::string file = kpe_test::object_npy("\x80\x02" + std::string(20'000'000, 'N') + ".");
  expect_import_refused("results.npy", file, {"pickle at byte", "would hold more than 54.1 MiB"});
}

// One 1 MB caption stored once and referenced by 1,000 samples: a 1.6 MB
// file became a 1 GB corpus. What a pickle's values expand to, a shared
// value counted once per reference, is bounded by its size; and a caption
// is at most kMaxCaptionBytes, shared or not.
TEST(CliHostilePickles, OneMegabyteCaptionReferencedByEverySampleIsRefused) {
  MdmPickle results;
  results.samples = 1000;
  results.shared_caption = std::string(1 << 20, 'a');
  expect_import_refused("results.npy", kpe_test::object_npy(results.pickle()),
                        {"pickle expands to more than 19.0 MiB (19957144 bytes) (a value the memo shares counted at "
                         "each reference), the most kpe allows for a pickle of 1.5 MiB (1589964 bytes)"});
  MdmPickle once;
  once.captions = {"a person walks", std::string(1 << 20, 'a')};
  expect_import_refused("results.npy", kpe_test::object_npy(once.pickle()),
                        {"'text' of rep0/00001 is 1048576 bytes, over the 16384 a caption may hold"});
}

// Captions within the limit, one referenced by 5,000 samples: 80 MB of text
// from a 2.7 MB file.
TEST(CliHostilePickles, CaptionReferencedByManySamplesIsRefusedPastTheExpansionBound) {
  MdmPickle results;
  results.samples = 5000;
  results.shared_caption = std::string(kMaxCaptionBytes, 'a');
  expect_import_refused("results.npy", kpe_test::object_npy(results.pickle()), {"expands to more than"});
}

MdmPickle with_caption(const std::string& caption) {
  MdmPickle results;
  results.captions = {"a person walks", caption};
  return results;
}

// A caption that is not UTF-8 was written into a corpus that `extract` and
// `kpg eval` then refused; one with a NUL byte was cut at it.
TEST(CliHostilePickles, CaptionThatIsNotUtf8IsRefusedNamingTheSample) {
  expect_import_refused("results.npy", kpe_test::object_npy(with_caption("caf\xe9").pickle()),
                        {"MDM results 'text' of rep0/00001 is not valid UTF-8"});
}

TEST(CliHostilePickles, CaptionWithANulIsRefusedNamingTheSample) {
  expect_import_refused("results.npy", kpe_test::object_npy(with_caption("walks\0 then runs"s).pickle()),
                        {"MDM results 'text' of rep0/00001 holds a NUL byte (at byte 5)"});
}

// Caption files: the .txt beside a motion and a --texts table file.
TEST(CliHostileCaptions, CaptionFileWithANulIsRefused) {
  expect_import_refused("walk.bvh", kpe_test::synthetic_bvh(),
                        {"walk.txt: line 2: holds a NUL byte (at byte 8)"}, kpe_test::kFixedOverheadBytes,
                        {{"walk.txt", "a person walks\na person\0 runs\n"s}}, "walk.txt");
}

TEST(CliHostileCaptions, CaptionLineOverTheLimitIsRefused) {
  expect_import_refused("walk.bvh", kpe_test::synthetic_bvh(),
                        {"walk.txt: line 1: is 16385 bytes, over the 16384 a caption may hold"},
                        kpe_test::kFixedOverheadBytes,
                        {{"walk.txt", std::string(kMaxCaptionBytes + 1, 'a') + "\n"}}, "walk.txt");
}

TEST(CliHostileCaptions, TextsTableWithANulIsRefusedBeforeAnyImport) {
  TempDir dir;
  kpe_test::write_file(dir.path() / "walk.bvh", kpe_test::synthetic_bvh());
  const std::string table = dir.file("texts.tsv");
  kpe_test::write_file(table, "walk\ta person walks\nwalk\0run\ta person runs\n"s);
  const auto before = dir.entries();
  const kpe_test::CliRun run = kpe_test::run_kpe(
      dir, "import " + dir.file("walk.bvh") + " --texts " + table + " -o " + dir.file("c.h5") + " -q");
  EXPECT_NE(run.status, 0);
  kpe_test::expect_one_clean_line(run.err);
  EXPECT_NE(run.err.find(table + ": line 2: holds a NUL byte (at byte 4)"), std::string::npos) << run.err;
  EXPECT_EQ(dir.entries().size(), before.size()) << "output left behind";
}

}  // namespace
}  // namespace kpe
