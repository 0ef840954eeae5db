// `kpe import` end to end on files the tests write: every format into a
// corpus whose joints are checked against positions worked out by hand (in
// metres, z up), names and order of the walk, captions, per-sequence rates,
// bad files listed and stored while the rest imports, --strict (resumable
// imports: test_import_resume.cpp; the real recordings of
// ../shared/motion-samples: test_import_recordings.cpp).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/io/npy.h"
#include "host/hdf5/atomic_output.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/corpus_writer.h"
#include "host/hdf5/growing_dataset.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"
#include "host/hdf5/resume_record_slots.h"
#include "host/import/import_run.h"
#include "tests/host/import/import_fixtures.h"
#include "tests/host/import/import_run_support.h"
#include "tests/support/cli_support.h"
#include "tests/support/engine_test_support.h"
#include "tests/support/numpy_python.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

using namespace import_run_test;
using kpe_test::write_npz;




TEST(ImportRun, BvhJointsInMetresZUpWithTheGuessedUnitNoted) {
  TempDir dir;
  write_file(dir.path() / "src" / "walk.bvh", kpe_test::synthetic_bvh());
  const ImportSummary s = run_import(request_for({dir.file("src")}, dir.file("c.h5")));
  EXPECT_EQ(s.files, 1);
  EXPECT_EQ(s.sequences, 1);
  EXPECT_EQ(s.frames, 2);
  EXPECT_TRUE(s.failures.empty());
  const Written w = read_written(dir.file("c.h5"));
  ASSERT_EQ(w.names, std::vector<std::string>{"walk"});
  EXPECT_EQ(w.skeleton, "kp15");  // no eyes in the skeleton
  ASSERT_EQ(w.num_joints, 15);
  EXPECT_EQ(w.fps, std::vector<double>{30.0});  // Frame Time 0.0333333
  for (int j = 0; j < 15; ++j) {
    const std::vector<double>& p = kpe_test::kBvhRestKp15[j];
    expect_point(w.at(0, 0, j), z_up(p, 0.01));
    // Frame 1: turned 90 degrees about y around the hips, hips moved +5 z.
    expect_point(w.at(0, 1, j), z_up({p[2], p[1], -p[0] + 5}, 0.01));
  }
  ASSERT_EQ(w.notes.size(), 2u);
  kpe_test::expect_mentions(w.notes[0], {"BVH units guessed as cm", "0.01 m per unit"});
  EXPECT_EQ(w.notes[1], kBvhUpNote);
  EXPECT_EQ(s.notes, w.notes);
}

TEST(ImportRun, ScaleOverridesTheUnitGuess) {
  TempDir dir;
  write_file(dir.path() / "walk.bvh", kpe_test::synthetic_bvh());
  ImportRequest r = request_for({dir.file("walk.bvh")}, dir.file("c.h5"));
  r.options.metres_per_unit = 0.056444;
  EXPECT_EQ(run_import(r).notes, std::vector<std::string>{kBvhUpNote});
  const Written w = read_written(dir.file("c.h5"));
  expect_point(w.at(0, 0, 10), z_up(kpe_test::kBvhRestKp15[10], 0.056444));
  EXPECT_EQ(w.notes, std::vector<std::string>{kBvhUpNote});
  // With the up axis given too, nothing is assumed.
  r.options.up_axis = UpAxis::y;
  r.force = true;
  EXPECT_TRUE(run_import(r).notes.empty());
}

TEST(ImportRun, HumanMl3dJointsInCAndFortranOrderWithTheirTexts) {
  TempDir dir;
  const std::vector<float> a = ramp(3, 22), b = ramp(4, 22, 5);
  write_file(dir.path() / "new_joints" / "000001.npy", npy_bytes<float>({3, 22, 3}, a));
  const std::vector<double> b64(b.begin(), b.end());
  write_file(dir.path() / "new_joints" / "000002.npy", npy_bytes<double>({4, 22, 3}, b64, true));
  write_file(dir.path() / "texts" / "000001.txt",
             "a man kicks with his left leg#a/DET man/NOUN#0.0#0.0\nsomeone kicks#someone/PRON#0.0#0.0\n");
  ImportRequest r = request_for({dir.file("new_joints")}, dir.file("c.h5"));
  r.options.format = ImportFormat::humanml3d;
  r.texts = dir.file("texts");
  run_import(r);
  const Written w = read_written(dir.file("c.h5"));
  ASSERT_EQ(w.names, (std::vector<std::string>{"000001", "000002"}));
  EXPECT_EQ(w.texts, (std::vector<std::string>{"a man kicks with his left leg", ""}));
  EXPECT_EQ(w.texts_all, (std::vector<std::string>{"a man kicks with his left leg\nsomeone kicks", ""}));
  EXPECT_EQ(w.skeleton, "humanml3d");
  EXPECT_EQ(w.fps, (std::vector<double>{20.0, 20.0}));
  for (int64_t t = 0; t < 3; ++t)
    for (int j = 0; j < 22; ++j) {
      const float* src = a.data() + (t * 22 + j) * 3;
      expect_point(w.at(0, t, j), z_up({src[0], src[1], src[2]}));
    }
  for (int64_t t = 0; t < 4; ++t)
    for (int j = 0; j < 22; ++j) {
      const float* src = b.data() + (t * 22 + j) * 3;
      expect_point(w.at(1, t, j), z_up({src[0], src[1], src[2]}));
    }
}

TEST(ImportRun, HumanMl3dFeatureVectorsAreDenormalisedAndRecovered) {
  TempDir dir;
  // Features: no turning, root moving +0.1 z a frame in its own frame, root
  // height 0.9, joint j at (0.01 j, 0.05 j, 0.02 j) from the root. Stored
  // normalised with mean 0.5 and std 2 in every column.
  constexpr int64_t T = 4;
  std::vector<float> features(T * 263, 0.0f), mean(263, 0.5f), stdev(263, 2.0f);
  for (int64_t t = 0; t < T; ++t) {
    float* d = features.data() + t * 263;
    d[2] = 0.1f;
    d[3] = 0.9f;
    for (int j = 1; j < 22; ++j) {
      d[4 + (j - 1) * 3 + 0] = 0.01f * j;
      d[4 + (j - 1) * 3 + 1] = 0.05f * j;
      d[4 + (j - 1) * 3 + 2] = 0.02f * j;
    }
    for (int c = 0; c < 263; ++c) d[c] = (d[c] - 0.5f) / 2.0f;
  }
  write_file(dir.path() / "new_joint_vecs" / "000007.npy", npy_bytes<float>({T, 263}, features));
  write_file(dir.path() / "Mean.npy", npy_bytes<float>({263}, mean));
  write_file(dir.path() / "Std.npy", npy_bytes<float>({263}, stdev));
  ImportRequest r = request_for({dir.file("new_joint_vecs")}, dir.file("c.h5"));
  r.options.mean = dir.file("Mean.npy");
  r.options.std = dir.file("Std.npy");
  run_import(r);  // auto: detected from the folder and the width
  const Written w = read_written(dir.file("c.h5"));
  ASSERT_EQ(w.names, std::vector<std::string>{"000007"});
  EXPECT_EQ(w.skeleton, "humanml3d");
  EXPECT_EQ(w.fps, std::vector<double>{20.0});
  for (int64_t t = 0; t < T; ++t) {
    expect_point(w.at(0, t, 0), z_up({0, 0.9, 0.1 * t}));
    for (int j = 1; j < 22; ++j) expect_point(w.at(0, t, j), z_up({0.01 * j, 0.05 * j, 0.02 * j + 0.1 * t}));
  }
}

TEST(ImportRun, GenericArraysWithLeadingOneAndSiblingCaptions) {
  TempDir dir;
  const std::vector<float> a = ramp(5, 17);
  write_file(dir.path() / "out" / "sample0_pred.npy", npy_bytes<float>({1, 5, 17, 3}, a));
  write_file(dir.path() / "out" / "sample0_pred.txt", "a person jumps\n");
  ImportRequest r = request_for({dir.file("out")}, dir.file("c.h5"));
  r.options.format = ImportFormat::npy;
  r.options.fps = 25.0;
  run_import(r);
  const Written w = read_written(dir.file("c.h5"));
  ASSERT_EQ(w.names, std::vector<std::string>{"sample0_pred"});
  EXPECT_EQ(w.texts, std::vector<std::string>{"a person jumps"});
  EXPECT_EQ(w.skeleton, "kp17");
  EXPECT_EQ(w.fps, std::vector<double>{25.0});
  // kp17 arrays are z up already: stored as they are.
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(w.joints[i], a[i]);
}

TEST(ImportRun, NamesFollowTheSortedWalkThenFileSources) {
  TempDir dir;
  for (const char* name : {"src/z.NPY", "src/a/b.npy", "src/a/a.npy", "src/A.npy", "x.npy"})
    write_file(dir.path() / name, npy_bytes<float>({3, 17, 3}, ramp(3, 17)));
  write_file(dir.path() / "captions.tsv", "a/b\tthe b motion\nx\tthe x motion\n");
  // A trailing slash on a folder changes no name.
  ImportRequest r = request_for({dir.file("src") + "/", dir.file("x.npy")}, dir.file("c.h5"));
  r.texts = dir.file("captions.tsv");
  run_import(r);
  const Written w = read_written(dir.file("c.h5"));
  EXPECT_EQ(w.names, (std::vector<std::string>{"A", "a/a", "a/b", "z", "x"}));
  EXPECT_EQ(w.texts, (std::vector<std::string>{"", "", "the b motion", "", "the x motion"}));
  EXPECT_TRUE(w.texts_all.empty());  // one caption each: /texts says it all
}

// A caption file that is not UTF-8 (a Latin-1 byte; an overlong "/",
// which a decoder may turn into a path separator) is refused naming its
// line, before any output exists.
TEST(ImportRun, CaptionsThatAreNotUtf8AreRefused) {
  TempDir dir;
  write_file(dir.path() / "src" / "a.npy", npy_bytes<float>({3, 17, 3}, ramp(3, 17)));
  for (const std::string bad : {"caf\xe9", "a\xc0\xaf" "b"}) {
    write_file(dir.path() / "captions.tsv", "x\tfine\na\t" + bad + "\n");
    ImportRequest r = request_for({dir.file("src")}, dir.file("c.h5"));
    r.texts = dir.file("captions.tsv");
    kpe_test::expect_mentions(kpe_test::error_of([&] { run_import(r); }), {"captions.tsv", "line 2", "not valid UTF-8"});
    EXPECT_FALSE(fs::exists(dir.file("c.h5")));
  }
}

// A synthetic body model of J joints (52: SMPL+H, 55: SMPL-X): vertex j is
// joint j's rest position (J_regressor the identity), a chain (parent j - 1)
// with joint j at (0.01 j, 0, 1 + 0.02 j); one shape direction lifts every
// vertex by 0.1.
void write_body_model(const fs::path& path, int J) {
  std::vector<double> vt, sd, jr(J * J, 0.0), kt(2 * J);
  for (int j = 0; j < J; ++j) {
    vt.insert(vt.end(), {0.01 * j, 0.0, 1.0 + 0.02 * j});
    sd.insert(sd.end(), {0.0, 0.0, 0.1});
    jr[j * J + j] = 1.0;
    kt[j] = j == 0 ? -1.0 : j - 1;
    kt[J + j] = j;
  }
  write_npz(path, {{"v_template.npy", npy_bytes<double>({J, 3}, vt)},
                   {"shapedirs.npy", npy_bytes<double>({J, 3, 1}, sd)},
                   {"J_regressor.npy", npy_bytes<double>({J, J}, jr)},
                   {"kintree_table.npy", npy_bytes<double>({2, J}, kt)}});
}

TEST(ImportRun, AmassSequencesThroughASyntheticBodyModel) {
  TempDir dir;
  write_body_model(dir.path() / "model.npz", 52);
  // Frame 0 at rest, frames 1-4 with the root turned 90 degrees about z (5
  // frames at 120 fps: 2 at 30).
  constexpr int64_t T = 5;
  std::vector<double> poses(T * 156, 0.0), trans(T * 3, 0.0);
  trans[0] = 0.5;
  for (int64_t t = 1; t < T; ++t) {
    poses[t * 156 + 2] = std::numbers::pi / 2;
    trans[t * 3 + 1] = 1;
  }
  // AMASS's gender is a string array: not a number, left out.
  std::string gender = npy_bytes<float>({1}, {0.0f});
  gender.replace(gender.find("<f4"), 3, "<U1");
  write_npz(dir.path() / "amass" / "s1" / "walk_poses.npz",
            {{"poses.npy", npy_bytes<double>({T, 156}, poses)},
             {"trans.npy", npy_bytes<double>({T, 3}, trans)},
             {"betas.npy", npy_bytes<double>({1}, {1.0})},
             {"mocap_framerate.npy", npy_bytes<double>({}, {120.0})},
             {"gender.npy", gender}});
  ImportRequest r = request_for({dir.file("amass")}, dir.file("c.h5"));
  r.options.body_model = dir.file("model.npz");
  const ImportSummary s = run_import(r);
  ASSERT_TRUE(s.failures.empty()) << s.failures.front().reason;
  const Written w = read_written(dir.file("c.h5"));
  ASSERT_EQ(w.names, std::vector<std::string>{"s1/walk_poses"});
  EXPECT_EQ(w.skeleton, "smplh");
  ASSERT_EQ(w.num_joints, 52);
  EXPECT_EQ(w.fps, std::vector<double>{120.0});
  for (int j = 0; j < 52; ++j) {
    // betas 1: everything 0.1 higher; AMASS is z up already.
    expect_point(w.at(0, 0, j), {0.5 + 0.01 * j, 0, 1.1 + 0.02 * j});
    // Rz(90) of the offset (0.01 j, 0, 0.02 j) from the root: (0, 0.01 j, 0.02 j).
    expect_point(w.at(0, 1, j), {0, 1 + 0.01 * j, 1.1 + 0.02 * j});
  }
}

TEST(ImportRun, MotionXSequencesAreYUpAndNoteTheirTruncatedBetas) {
  TempDir dir;
  write_body_model(dir.path() / "smplx.npz", 55);
  write_body_model(dir.path() / "smplh.npz", 52);
  // Two frames at 30 fps: at rest, then the root turned 90 degrees about y
  // (Motion-X is y up) and moved by (0, 0, 1); ten betas, the first 1.
  std::vector<double> m(2 * 322, 0.0);
  m[322 + 1] = std::numbers::pi / 2;
  m[322 + 311] = 1;
  m[312] = m[322 + 312] = 1;
  for (const char* name : {"a.npy", "b.npy"}) write_file(dir.path() / "motionx" / name, npy_bytes<double>({2, 322}, m));
  ImportRequest r = request_for({dir.file("motionx")}, dir.file("c.h5"));
  r.options.body_model = dir.file("smplx.npz");
  const ImportSummary s = run_import(r);
  ASSERT_TRUE(s.failures.empty()) << s.failures.front().reason;
  const Written w = read_written(dir.file("c.h5"));
  EXPECT_EQ(w.skeleton, "smplx");
  ASSERT_EQ(w.num_joints, 55);
  EXPECT_EQ(w.fps, (std::vector<double>{30.0, 30.0}));
  for (int j = 0; j < 55; ++j) {
    // The model's coordinates are the file's: y up, betas 1 adding 0.1 to the third.
    expect_point(w.at(0, 0, j), z_up({0.01 * j, 0, 1.1 + 0.02 * j}));
    // Ry(90) of the offset (0.01 j, 0, 0.02 j) from the root: (0.02 j, 0, -0.01 j).
    expect_point(w.at(1, 1, j), z_up({0.02 * j, 0, 1.1 - 0.01 * j + 1}));
  }
  // The model has one shape direction: the same note for both files, once;
  // then what Motion-X files do not say.
  ASSERT_EQ(w.notes.size(), 2u);
  kpe_test::expect_mentions(w.notes[0], {"10 betas"});
  EXPECT_EQ(w.notes[0].find("a.npy"), std::string::npos) << w.notes[0];
  EXPECT_EQ(w.notes[1], "Motion-X parameters taken as 30 fps, y up (--fps, --up-axis set them)");

  // An SMPL+H model for SMPL-X parameters: a bad file naming both.
  r.options.body_model = dir.file("smplh.npz");
  r.force = true;
  r.strict = true;
  kpe_test::expect_mentions(kpe_test::error_of([&] { run_import(r); }), {"a.npy", "smplh.npz"});
}

TEST(ImportRun, BvhWithAnotherNamingNeedsAMap) {
  TempDir dir;
  std::string text = kpe_test::synthetic_bvh();
  for (size_t at = text.find("JOINT "); at != std::string::npos; at = text.find("JOINT ", at + 1))
    text.insert(at + 6, "x_");
  text.insert(text.find("ROOT ") + 5, "x_");
  write_file(dir.path() / "renamed.bvh", text);
  ImportRequest r = request_for({dir.file("renamed.bvh")}, dir.file("c.h5"));
  r.options.metres_per_unit = 0.01;
  kpe_test::expect_mentions(kpe_test::error_of([&] { run_import(r); }),
                            {"renamed.bvh", "left_wrist", "no motion could be imported"});
  std::string map = "# the synthetic skeleton, prefixed\n";
  const char* kp[] = {"pelvis", "left_hip", "right_hip", "left_knee", "right_knee", "left_foot", "right_foot", "neck",
                      "left_shoulder", "right_shoulder", "head", "left_elbow", "right_elbow", "left_wrist", "right_wrist"};
  const char* source[] = {"Hips", "LeftHip", "RightHip", "LeftKnee", "RightKnee", "LeftToe", "RightToe", "Neck",
                          "LeftShoulder", "RightShoulder", "Head", "LeftElbow", "RightElbow", "LeftWrist", "RightWrist"};
  for (int j = 0; j < 15; ++j) map += std::string(kp[j]) + " = x_" + source[j] + "\n";
  write_file(dir.path() / "map.txt", map);
  r.options.map_file = dir.file("map.txt");
  run_import(r);
  const Written w = read_written(dir.file("c.h5"));
  for (int j = 0; j < 15; ++j) expect_point(w.at(0, 0, j), z_up(kpe_test::kBvhRestKp15[j], 0.01));
}

TEST(ImportRun, UpAxisAndUnitsOptionsConvertGenericArrays) {
  TempDir dir;
  const std::vector<float> a = ramp(3, 24);
  write_file(dir.path() / "smpl.npy", npy_bytes<float>({3, 24, 3}, a));
  ImportRequest r = request_for({dir.file("smpl.npy")}, dir.file("c.h5"));
  r.options.up_axis = UpAxis::y;
  r.options.metres_per_unit = 0.01;
  run_import(r);
  const Written w = read_written(dir.file("c.h5"));
  EXPECT_EQ(w.skeleton, "smpl");  // from the joint count
  EXPECT_EQ(w.fps, (std::vector<double>{30.0}));
  for (int64_t t = 0; t < 3; ++t)
    for (int j = 0; j < 24; ++j) {
      const float* src = a.data() + (t * 24 + j) * 3;
      expect_point(w.at(0, t, j), z_up({src[0], src[1], src[2]}, 0.01));
    }
}

TEST(ImportRun, MdmResultsWrittenByNumpy) {
  if (!kpe_test::has_numpy_python()) GTEST_SKIP() << "no NumPy in " << kpe_test::kNumpyPython;
  TempDir dir;
  kpe_test::run_numpy_script(dir.path(), R"(
import sys, numpy as np
motion = np.zeros((4, 22, 3, 6), dtype=np.float32)
for n in range(4):
    for t in range(6):
        motion[n, :, :, t] = n + 0.01 * t + 0.1 * np.arange(22)[:, None] + np.arange(3)[None, :]
np.save(sys.argv[1], {'motion': motion, 'text': ['walk', 'run', 'walk', 'run'],
                      'lengths': np.array([6, 3, 5, 2]), 'num_samples': 2, 'num_repetitions': 2},
        allow_pickle=True)
)", dir.file("results.npy"));
  run_import(request_for({dir.file("results.npy")}, dir.file("c.h5")));
  const Written w = read_written(dir.file("c.h5"));
  EXPECT_EQ(w.names, (std::vector<std::string>{"rep0/00000", "rep0/00001", "rep1/00000", "rep1/00001"}));
  EXPECT_EQ(w.texts, (std::vector<std::string>{"walk", "run", "walk", "run"}));
  EXPECT_EQ(w.offsets, (std::vector<int64_t>{0, 6, 9, 14, 16}));
  EXPECT_EQ(w.skeleton, "humanml3d");
  EXPECT_EQ(w.fps, std::vector<double>(4, 20.0));
  for (int n = 0; n < 4; ++n)
    for (int64_t t = 0; t < w.offsets[n + 1] - w.offsets[n]; ++t)
      expect_point(w.at(n, t, 7), z_up({n + 0.01 * t + 0.7, n + 0.01 * t + 1.7, n + 0.01 * t + 2.7}));
}

// One folder of good and bad files: the good ones import, in order, and each
// bad one is listed with a reason naming it.
struct MixedSources {
  TempDir dir;
  MixedSources() {
    const fs::path src = dir.path() / "src";
    write_file(src / "a_good.bvh", kpe_test::synthetic_bvh());
    write_file(src / "b_truncated.bvh", kpe_test::synthetic_bvh(3));
    std::vector<float> nan = ramp(3, 15);
    nan[20] = std::nanf("");
    write_file(src / "c_nan.npy", npy_bytes<float>({3, 15, 3}, nan));
    write_file(src / "d_other_skeleton.npy", npy_bytes<float>({3, 22, 3}, ramp(3, 22)));
    write_file(src / "e_corrupt.npz", "PK\x03\x04 not really a zip");
    write_npz(src / "f_no_parameters.npz", {{"x.npy", npy_bytes<float>({2}, {1, 2})}});
    write_file(src / "g_good.npy", npy_bytes<float>({4, 15, 3}, ramp(4, 15)));
  }
};

TEST(ImportRun, BadFilesAreListedAndStoredWhileTheRestImports) {
  MixedSources m;
  write_body_model(m.dir.path() / "model.npz", 52);
  ImportRequest r = request_for({m.dir.file("src")}, m.dir.file("c.h5"));
  r.options.body_model = m.dir.file("model.npz");
  const ImportSummary s = run_import(r);
  EXPECT_EQ(s.files, 7);
  EXPECT_EQ(s.sequences, 2);
  const Written w = read_written(m.dir.file("c.h5"));
  EXPECT_EQ(w.names, (std::vector<std::string>{"a_good", "g_good"}));
  const std::vector<std::string> bad = {"b_truncated", "c_nan", "d_other_skeleton", "e_corrupt", "f_no_parameters"};
  EXPECT_EQ(w.error_names, bad);
  ASSERT_EQ(w.error_reasons.size(), bad.size());
  ASSERT_EQ(s.failures.size(), bad.size());
  for (size_t i = 0; i < bad.size(); ++i) {
    EXPECT_EQ(s.failures[i].reason, w.error_reasons[i]);
    EXPECT_NE(w.error_reasons[i].find(bad[i]), std::string::npos) << w.error_reasons[i];
    EXPECT_EQ(w.error_reasons[i].find('\n'), std::string::npos) << w.error_reasons[i];
  }
  kpe_test::expect_mentions(w.error_reasons[1], {"frame 0 joint 6", "non-finite"});
  kpe_test::expect_mentions(w.error_reasons[2], {"humanml3d", "kp15", "one skeleton per corpus"});
  kpe_test::expect_mentions(w.error_reasons[4], {"no SMPL-family parameters"});
}

TEST(ImportRun, StrictFailsOnTheFirstBadFileWithNoOutput) {
  MixedSources m;
  ImportRequest r = request_for({m.dir.file("src")}, m.dir.file("c.h5"));
  r.strict = true;
  const std::string message = kpe_test::error_of([&] { run_import(r); });
  EXPECT_NE(message.find("b_truncated"), std::string::npos) << message;
  EXPECT_EQ(m.dir.entries(), std::vector<std::string>{"src"});
}

TEST(ImportRun, StrictResumableImportsLeaveNoPartialFile) {
  MixedSources m;
  ImportRequest r = request_for({m.dir.file("src")}, m.dir.file("c.h5"));
  r.strict = true;
  r.resume = true;
  kpe_test::expect_mentions(kpe_test::error_of([&] { run_import(r); }), {"b_truncated"});
  EXPECT_EQ(m.dir.entries(), std::vector<std::string>{"src"});
}

TEST(ImportRun, DuplicateNamesAreBadFiles) {
  TempDir dir;
  for (const char* name : {"one/x.npy", "two/x.npy"})
    write_file(dir.path() / name, npy_bytes<float>({3, 17, 3}, ramp(3, 17)));
  const ImportSummary s = run_import(request_for({dir.file("one"), dir.file("two")}, dir.file("c.h5")));
  EXPECT_EQ(s.sequences, 1);
  ASSERT_EQ(s.failures.size(), 1u);
  kpe_test::expect_mentions(s.failures[0].reason, {"two/x.npy", "'x' is already in the corpus"});
}

TEST(ImportRun, NothingImportedAndExistingOutputsLeaveNoFile) {
  TempDir dir;
  write_file(dir.path() / "src" / "bad.bvh", kpe_test::synthetic_bvh(5));
  kpe_test::expect_mentions(kpe_test::error_of([&] { run_import(request_for({dir.file("src")}, dir.file("c.h5"))); }),
                            {"c.h5", "no motion could be imported", "1 of 1 files failed"});
  EXPECT_FALSE(fs::exists(dir.file("c.h5")));
  write_file(dir.path() / "src" / "bad.bvh", kpe_test::synthetic_bvh());
  write_file(dir.path() / "c.h5", "keep me");
  kpe_test::expect_mentions(kpe_test::error_of([&] { run_import(request_for({dir.file("src")}, dir.file("c.h5"))); }),
                            {"c.h5", "--force"});
  EXPECT_EQ(kpe_test::read_file_bytes(dir.file("c.h5")), "keep me");
  ImportRequest forced = request_for({dir.file("src")}, dir.file("c.h5"));
  forced.force = true;
  run_import(forced);
  EXPECT_EQ(read_written(dir.file("c.h5")).names, std::vector<std::string>{"bad"});
}

}  // namespace
}  // namespace kpe
