// `kpe import` says what it assumed and refuses what cannot be a body: a
// 22-joint array is taken as HumanML3D (20 fps, y up, metres) and says so
// once, on stderr and in /import_notes; a z-up array imported without
// --up-axis z, a clip in centimetres or a body moving faster than a body can
// is a bad file whose reason names the option that fixes it, and imports
// with that option or with --no-sanity. The body is the procedural walker
// laid into the SMPL-22 joints of HumanML3D's `new_joints`.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "engine/motion/synthetic_motion.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "host/import/import_run.h"
#include "tests/host/cli/hostile_input_support.h"
#include "tests/host/import/import_fixtures.h"
#include "tests/support/cli_support.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

using kpe_test::CliRun;
using kpe_test::TempDir;

constexpr int64_t kFrames = 60;
constexpr const char* kAssumedNote =
    "kpe import: note: arrays of 22 joints taken as skeleton humanml3d (--skeleton sets it), 20 fps, y up, metres "
    "(--fps, --up-axis, --units set them)\n";

// The SMPL-22 joint each KP joint of the walker becomes (HumanML3D has no
// eyes); the joints KP does not read (spine, ankles, collars) sit on the
// pelvis, which no check reads them from.
constexpr int kSmpl22Of[kNumJoints] = {0, 1, 2, 4, 5, 10, 11, 12, 16, 17, 15, 18, 19, 20, 21, -1, -1};

enum class Axes { y_up, z_up };

// The walker as a [T, 22, 3] array in `scale` units: y up (as HumanML3D
// stores it) or z up (as kpe stores it, and as an exporter may write it).
std::vector<float> walker_array(Axes axes, float scale = 1.0f, uint64_t seed = 3) {
  const std::vector<float> kp = synthetic_walk(kFrames, seed);
  std::vector<float> out(kFrames * 22 * 3);
  for (int64_t t = 0; t < kFrames; ++t) {
    const float* frame = kp.data() + t * kNumJoints * 3;
    for (int s = 0; s < 22; ++s)
      for (int c = 0; c < 3; ++c) out[(t * 22 + s) * 3 + c] = frame[c];  // the pelvis
    for (int j = 0; j < kNumJoints; ++j) {
      if (kSmpl22Of[j] < 0) continue;
      const float* p = frame + j * 3;
      float* q = out.data() + (t * 22 + kSmpl22Of[j]) * 3;
      // z up (x, y, z) is y up (x, z, -y): what point_to_metres_z_up turns back.
      q[0] = p[0] * scale;
      q[1] = (axes == Axes::y_up ? p[2] : p[1]) * scale;
      q[2] = (axes == Axes::y_up ? -p[1] : p[2]) * scale;
    }
  }
  return out;
}

std::string npy_of(const std::vector<float>& joints) {
  return kpe_test::npy_bytes<float>({static_cast<int64_t>(joints.size() / 66), 22, 3}, joints);
}

CliRun import(const TempDir& dir, const std::string& sources, const std::string& options = "") {
  return kpe_test::run_kpe(dir, "import " + sources + " -o " + dir.file("c.h5") + " -q " + options);
}

std::vector<std::string> strings_of(const std::string& corpus, const std::string& dataset) {
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(corpus).file;
  if (!has_link(file.get(), dataset.substr(0, dataset.find('/')))) return {};
  return read_string_dataset(file.get(), dataset, corpus, nullptr);
}

size_t count_of(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++n;
  return n;
}

// The assumption is printed once however many files make it, and stored.
TEST(CliImportSanity, AssumedRateAxisAndUnitAreNotedOnceAndStored) {
  TempDir dir;
  for (const char* name : {"a.npy", "b.npy", "c.npy"})
    kpe_test::write_file(dir.path() / "src" / name, npy_of(walker_array(Axes::y_up)));
  const CliRun run = import(dir, dir.file("src"));
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.err, kAssumedNote);
  EXPECT_EQ(count_of(run.err, "kpe import: note:"), 1u);
  const std::string stored = std::string(kAssumedNote).substr(18);
  EXPECT_EQ(strings_of(dir.file("c.h5"), kImportNotes),
            std::vector<std::string>{stored.substr(0, stored.size() - 1)});
  // Told the rate and the axis, only the unit is assumed.
  ASSERT_EQ(import(dir, dir.file("src"), "--force --fps 20 --up-axis y --skeleton humanml3d").status, 0);
  EXPECT_EQ(strings_of(dir.file("c.h5"), kImportNotes),
            std::vector<std::string>{"humanml3d arrays taken as metres (--units sets it)"});
}

// The first case: exit 0 with the body lying flat before.
TEST(CliImportSanity, AZUpArrayWithoutUpAxisZIsRefusedNamingIt) {
  const std::string line = kpe_test::expect_import_fails(
      "zup.npy", npy_of(walker_array(Axes::z_up)),
      {"head above the pelvis in 0% of frames, along the source's z axis in 100%: z up? try --up-axis z"});
  EXPECT_EQ(count_of(line, "\n"), 1u);
  TempDir dir;
  kpe_test::write_file(dir.path() / "zup.npy", npy_of(walker_array(Axes::z_up)));
  const CliRun fixed = import(dir, dir.file("zup.npy"), "--up-axis z");
  ASSERT_EQ(fixed.status, 0) << fixed.err;
  const CorpusData corpus = read_corpus(dir.file("c.h5"));
  // Stored as it was: z up already. Frame 0's head is above its pelvis.
  EXPECT_GT(corpus.joints[15 * 3 + 2], corpus.joints[2] + 0.5f);
  ASSERT_EQ(import(dir, dir.file("zup.npy"), "--force --no-sanity").status, 0);
  EXPECT_EQ(read_corpus(dir.file("c.h5")).names, std::vector<std::string>{"zup"});
}

// The second case: a clip in centimetres, 165 m tall before.
TEST(CliImportSanity, ACentimetreClipIsRefusedNamingUnitsCm) {
  kpe_test::expect_import_fails("cm.npy", npy_of(walker_array(Axes::y_up, 100.0f)),
                                {"standing height 16", " m (a body is 0.5 to 2.5 m): centimetres? try --units cm"});
  TempDir dir;
  kpe_test::write_file(dir.path() / "cm.npy", npy_of(walker_array(Axes::y_up, 100.0f)));
  const CliRun fixed = import(dir, dir.file("cm.npy"), "--units cm");
  ASSERT_EQ(fixed.status, 0) << fixed.err;
  const CorpusData corpus = read_corpus(dir.file("c.h5"));
  EXPECT_GT(corpus.joints[15 * 3 + 2], 1.0f);  // the head, in metres
  EXPECT_LT(corpus.joints[15 * 3 + 2], 2.0f);
  ASSERT_EQ(import(dir, dir.file("cm.npy"), "--force --no-sanity").status, 0);
}

// A body teleporting (2 m a frame from frame 20 at 20 fps: 40 m/s for the
// last 2 s of the clip) is not a body's motion.
TEST(CliImportSanity, AMotionFasterThanABodyIsRefused) {
  std::vector<float> joints = walker_array(Axes::y_up);
  for (int64_t t = 20; t < kFrames; ++t)
    for (int s = 0; s < 22; ++s) joints[(t * 22 + s) * 3] += 2.0f * static_cast<float>(t - 19);
  kpe_test::expect_import_fails("fast.npy", npy_of(joints),
                                {"joints faster than 20 m/s for 2 s", "not one body's motion, or not 20 fps? --fps "
                                 "sets the rate"});
  TempDir dir;
  kpe_test::write_file(dir.path() / "fast.npy", npy_of(joints));
  EXPECT_EQ(import(dir, dir.file("fast.npy"), "--no-sanity").status, 0);
}

// In a folder the implausible files are bad files: listed, stored in
// /import_errors, the rest imported; --strict fails on the first.
TEST(CliImportSanity, ImplausibleFilesAreBadFilesOfABulkImport) {
  TempDir dir;
  kpe_test::write_file(dir.path() / "src" / "a_good.npy", npy_of(walker_array(Axes::y_up)));
  kpe_test::write_file(dir.path() / "src" / "b_cm.npy", npy_of(walker_array(Axes::y_up, 100.0f)));
  kpe_test::write_file(dir.path() / "src" / "c_zup.npy", npy_of(walker_array(Axes::z_up)));
  kpe_test::write_file(dir.path() / "src" / "d_good.npy", npy_of(walker_array(Axes::y_up, 1.0f, 4)));
  const CliRun run = import(dir, dir.file("src"));
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("4 files, 2 sequences"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("2 files skipped (see /import_errors)"), std::string::npos) << run.out;
  EXPECT_NE(run.err.find("kpe import: skipped " + dir.file("src/b_cm.npy") + ": standing height"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("kpe import: skipped " + dir.file("src/c_zup.npy") + ": head above the pelvis"),
            std::string::npos) << run.err;
  EXPECT_EQ(read_corpus(dir.file("c.h5")).names, (std::vector<std::string>{"a_good", "d_good"}));
  EXPECT_EQ(strings_of(dir.file("c.h5"), kImportErrorNames), (std::vector<std::string>{"b_cm", "c_zup"}));
  const std::vector<std::string> reasons = strings_of(dir.file("c.h5"), kImportErrorReasons);
  ASSERT_EQ(reasons.size(), 2u);
  EXPECT_NE(reasons[0].find("try --units cm"), std::string::npos) << reasons[0];
  EXPECT_NE(reasons[1].find("try --up-axis z"), std::string::npos) << reasons[1];

  const CliRun strict = import(dir, dir.file("src"), "--force --strict");
  EXPECT_EQ(strict.status, 1);
  kpe_test::expect_one_clean_line(strict.err);
  EXPECT_NE(strict.err.find(dir.file("src/b_cm.npy") + ": standing height"), std::string::npos) << strict.err;
}

// In an .npz or an MDM results file the motion is named: one bad member of
// several is a bad row, the rest import.
TEST(CliImportSanity, AnImplausibleMemberIsNamedAndTheOthersImport) {
  TempDir dir;
  kpe_test::write_npz(dir.path() / "outputs.npz", {{"good.npy", npy_of(walker_array(Axes::y_up))},
                                                   {"lying.npy", npy_of(walker_array(Axes::z_up))}});
  const CliRun run = import(dir, dir.file("outputs.npz"), "--format npy");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find(dir.file("outputs.npz") + ": motion 'outputs/lying': head above the pelvis"),
            std::string::npos) << run.err;
  EXPECT_EQ(read_corpus(dir.file("c.h5")).names, std::vector<std::string>{"outputs/good"});
}

}  // namespace
}  // namespace kpe
