// Input content in kpe's error lines: a file that holds control bytes, an
// escape sequence (ESC [ 2 J clears the screen), bytes that are not UTF-8 or
// a megabyte-long token still fails with one line that names the file and
// the item and shows that content escaped (see engine/base/shown_text.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "host/import/import_run.h"
#include "tests/host/cli/hostile_input_support.h"
#include "tests/host/import/import_fixtures.h"
#include "tests/support/cli_support.h"
#include "tests/support/error_message.h"

namespace kpe {
namespace {

using kpe_test::bvh_with;
using kpe_test::CliRun;
using kpe_test::expect_import_fails;
using kpe_test::expect_one_clean_line;
using kpe_test::TempDir;
using namespace std::string_literals;

TEST(CliHostileInput, BvhJointNameWithControlBytes) {
  expect_import_fails("joint.bvh", bvh_with("JOINT LeftKnee\n    {\n      OFFSET 0 -45 0",
                                            "JOINT Left\x1b[2J\x07\x7fKnee\n    {\n      OFFSET 0 -45 x"),
                      {R"(joint 'Left\x1b[2J\x07\x7fKnee' OFFSET: 'x' is not a number)"});
}

TEST(CliHostileInput, BvhJointNameThatIsNotUtf8) {
  expect_import_fails("latin1.bvh", bvh_with("JOINT LeftKnee\n    {\n      OFFSET 0 -45 0",
                                             "JOINT Caf\xe9\xc2\x9b\n    {\n      OFFSET 0 -45 x"),
                      {R"(joint 'Caf\xe9\u009b' OFFSET: 'x' is not a number)"});
}

TEST(CliHostileInput, BvhChannelNameWithAnEscapeSequence) {
  expect_import_fails("channel.bvh",
                      bvh_with("OFFSET 10 0 0\n    CHANNELS 3 Zrotation", "OFFSET 10 0 0\n    CHANNELS 3 Z\x1b[2Jrot"),
                      {R"(joint 'LeftHip': CHANNELS 3 lists 0 channels, then 'Z\x1b[2Jrot')"});
}

TEST(CliHostileInput, BvhNumberTokenWithControlBytes) {
  const std::string nul = "1\0" "00\x1b[2J"s;
  expect_import_fails("number.bvh", bvh_with("\n0 100 0 0", "\n0 " + nul + " 0 0"),
                      {R"(frame 0: '1\x0000\x1b[2J' is not a number)"});
}

TEST(CliHostileInput, BvhMegabyteTokenIsCut) {
  const std::string err =
      expect_import_fails("long.bvh", bvh_with("OFFSET 10 0 0", "OFFSET 10 " + std::string(1 << 20, 'A') + " 0"),
                          {"joint 'LeftHip' OFFSET: 'AAAA", "AAAA'... (1048576 bytes) is not a number"});
  EXPECT_LT(err.size(), 1024u) << "the token was not cut";
}

TEST(CliHostileInput, NpyHeaderFieldWithANewline) {
  expect_import_fails("header.npy",
                      kpe_test::npy_header("{'descr': '<f4\n\x1b[2J', 'fortran_order': False, 'shape': (2, 22, 3), }"),
                      {R"(unsupported dtype '<f4\n\x1b[2J')"});
}

// libzip reads a name that is not flagged UTF-8 as CP437, so a control byte
// arrives as a glyph (ESC as U+2190); what a UTF-8 name may still carry are
// the controls of UTF-8 itself: here NEL (C1) and a right-to-left override.
TEST(CliHostileInput, NpzMemberNameWithControls) {
  TempDir fixtures;
  const std::filesystem::path npz = fixtures.path() / "m.npz";
  kpe_test::write_npz(npz, {{"joints\xc2\x85\xe2\x80\xae.npy", "not an array"}});
  expect_import_fails("members.npz", kpe_test::slurp(npz.string()),
                      {R"(member 'joints\u0085\u202e.npy': not a .npy file)"}, "--format npy");
}

// A file name is input content too: a bad file whose name holds a newline,
// or bytes that are not UTF-8, is listed on one line, the import goes on past
// it, and /import_errors holds it as the line shows it (UTF-8, as h5py reads).
TEST(CliHostileInput, BulkImportListsHostileFileNamesOnOneLine) {
  TempDir dir;
  const std::filesystem::path src = dir.path() / "src";
  kpe_test::write_file(src / "a.bvh", kpe_test::synthetic_bvh());
  kpe_test::write_file(src / "bad\nname\x1b[2J.bvh", kpe_test::synthetic_bvh(3));
  kpe_test::write_file(src / "caf\xe9.bvh", kpe_test::synthetic_bvh());  // a good file, a name that is not UTF-8
  kpe_test::write_file(src / "d.bvh", kpe_test::synthetic_bvh());
  const std::string corpus = dir.file("c.h5");
  const CliRun run = kpe_test::run_kpe(dir, "import " + src.string() + " -o " + corpus + " -q");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("4 files, 2 sequences"), std::string::npos) << run.out;
  const std::vector<std::string> reasons = {
      (src / R"(bad\nname\x1b[2J.bvh)").string() + ":102: truncated: 2 frame lines of the 3 that Frames: declares",
      (src / R"(caf\xe9.bvh)").string() + R"(: sequence 'caf\xe9': the name is not valid UTF-8)"};
  for (const std::string& reason : reasons) {
    const size_t at = run.err.find("kpe import: skipped " + reason + "\n");
    ASSERT_NE(at, std::string::npos) << reason << " not in " << run.err;
    expect_one_clean_line(run.err.substr(at, run.err.find('\n', at) + 1 - at));
  }
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(corpus).file;
  EXPECT_EQ(read_string_dataset(file.get(), kImportErrorNames, corpus, nullptr),
            (std::vector<std::string>{R"(bad\nname\x1b[2J)", R"(caf\xe9)"}));
  EXPECT_EQ(read_string_dataset(file.get(), kImportErrorReasons, corpus, nullptr), reasons);
}

// An SMPL-X model as the .pkl its download also ships (a pickle: PROTO 2,
// an empty dict, STOP) is refused in one line that says the .npz form is
// read and where it comes from, before any motion is read.
TEST(CliHostileInput, PickleBodyModelSaysTheNpzFormIsNeeded) {
  TempDir dir;
  kpe_test::write_file(dir.path() / "walk.bvh", kpe_test::synthetic_bvh());
  const std::string model = dir.file("SMPLX_NEUTRAL.pkl");
  kpe_test::write_file(model, "\x80\x02}q\x00."s);
  const auto before = dir.entries();
  const CliRun run = kpe_test::run_kpe(
      dir, "import " + dir.file("walk.bvh") + " -o " + dir.file("c.h5") + " --body-model " + model + " -q");
  EXPECT_GT(run.status, 0);
  expect_one_clean_line(run.err);
  EXPECT_NE(run.err.find(model + ": a .pkl body model; kpe reads the .npz form (SMPLX_NEUTRAL.npz"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("np.savez"), std::string::npos) << run.err;
  EXPECT_EQ(dir.entries().size(), before.size()) << "output left behind";
}

// An argument is input too: CLI11's refusal of a path keeps its first line
// (the error; its second is CLI11's pointer to --help) one line.
TEST(CliHostileInput, RefusedArgumentIsShownOnOneLine) {
  TempDir dir;
  const CliRun run = kpe_test::run_kpe(dir, "import 'no\x1b[2Jsuch\nfile' -o " + dir.file("c.h5"));
  EXPECT_NE(run.status, 0);
  const std::string first = run.err.substr(0, run.err.find('\n') + 1);
  expect_one_clean_line(first);
  EXPECT_NE(first.find(R"(no\x1b[2Jsuch\nfile: no such file)"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace kpe
