// `kpe import` end to end on files the tests write: every format into a
// corpus whose joints are checked against positions worked out by hand (in
// metres, z up), names and order of the walk, captions, per-sequence rates,
// bad files listed and stored while the rest imports, --strict; resumable
// imports killed part way and continued; and the real recordings of
// ../shared/motion-samples.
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
#include "tests/support/cli_support.h"
#include "tests/support/engine_test_support.h"
#include "tests/support/numpy_python.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

namespace fs = std::filesystem;
using kpe_test::npy_bytes;
using kpe_test::TempDir;
using kpe_test::write_file;
using kpe_test::write_npz;

// The corpus as written: raw /joints and the import's own datasets.
struct Written {
  std::vector<std::string> names, texts;
  std::vector<double> fps;
  std::vector<int64_t> offsets;
  std::string skeleton;
  int num_joints = 0;
  std::vector<float> joints;
  std::vector<std::string> error_names, error_reasons, notes, texts_all;

  const float* at(int64_t sequence, int64_t frame, int joint) const {
    return joints.data() + ((offsets[sequence] + frame) * num_joints + joint) * 3;
  }
};

std::vector<std::string> optional_strings(hid_t file, const std::string& name, const std::string& path) {
  return has_link(file, name.substr(0, name.find('/'))) ? read_string_dataset(file, name, path, nullptr)
                                                         : std::vector<std::string>{};
}

Written read_written(const std::string& path) {
  const CorpusReader reader = CorpusReader::open(path);
  Written w;
  w.names = reader.names();
  w.texts = reader.texts();
  w.fps = reader.sequence_fps();
  w.offsets = reader.source_offsets();
  w.skeleton = reader.skeleton().name;
  w.num_joints = reader.num_joints();
  EXPECT_EQ(reader.format().up, UpAxis::z);
  EXPECT_EQ(reader.format().metres_per_unit, 1.0);
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path).file;
  w.joints.resize(static_cast<size_t>(reader.source_frames()) * w.num_joints * 3);
  const H5Handle joints(H5Dopen2(file.get(), "joints", H5P_DEFAULT));
  EXPECT_GE(H5Dread(joints.get(), H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, w.joints.data()), 0);
  w.error_names = optional_strings(file.get(), kImportErrorNames, path);
  w.error_reasons = optional_strings(file.get(), kImportErrorReasons, path);
  w.notes = optional_strings(file.get(), kImportNotes, path);
  w.texts_all = optional_strings(file.get(), kTextsAll, path);
  return w;
}

void expect_point(const float* got, std::array<double, 3> want, double tol = 1e-5) {
  EXPECT_NEAR(got[0], want[0], tol);
  EXPECT_NEAR(got[1], want[1], tol);
  EXPECT_NEAR(got[2], want[2], tol);
}

constexpr const char* kBvhUpNote = "BVH files taken as y up (--up-axis sets it)";
constexpr const char* kHumanml3dArraysNote =
    "arrays of 22 joints taken as skeleton humanml3d (--skeleton sets it), 20 fps, y up, metres (--fps, "
    "--up-axis, --units set them)";

// A y-up point in `scale` units to metres, z up: (x, y, z) -> (x, -z, y).
std::array<double, 3> z_up(const std::vector<double>& p, double scale = 1.0) {
  return {p[0] * scale, -p[2] * scale, p[1] * scale};
}

// Without the plausibility checks (--no-sanity): the files here are ramps
// of distinct values and hand-made poses that check conversion, not bodies.
// The checks are tested on bodies below (ImportPlausibility) and on the
// real recordings.
ImportRequest request_for(std::vector<std::string> sources, const std::string& output) {
  ImportRequest r;
  r.sources = std::move(sources);
  r.output = output;
  r.quiet = true;
  r.threads = 2;
  r.check_plausibility = false;
  return r;
}

// [T, J, 3] values v(t, j, c) = t / 100 + j / 10 + c, distinct everywhere.
std::vector<float> ramp(int64_t frames, int joints, float shift = 0) {
  std::vector<float> v;
  for (int64_t t = 0; t < frames; ++t)
    for (int j = 0; j < joints; ++j)
      for (int c = 0; c < 3; ++c) v.push_back(shift + 0.01f * t + 0.1f * j + c);
  return v;
}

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

// --- Resumable imports ---

// 40 kp17 arrays of 3 to 9 frames; every seventh has a NaN (a bad file), m005
// has one caption and m021 two, so /texts and /texts_all first appear in the
// middle of the walk.
struct ResumeSources {
  static constexpr int kFiles = 40;
  TempDir dir;
  ResumeSources() {
    for (int i = 0; i < kFiles; ++i) write_source(i, 3 + i % 7);
    write_file(dir.path() / "src" / "m005.txt", "a person waves\n");
    write_file(dir.path() / "src" / "m021.txt", "a person runs\nsomeone jogs\n");
  }
  void write_source(int i, int64_t frames) {
    std::vector<float> v = ramp(frames, 17, static_cast<float>(i));
    if (i % 7 == 6) v[5] = std::nanf("");
    char name[16];
    std::snprintf(name, sizeof name, "m%03d.npy", i);
    write_file(dir.path() / "src" / name, npy_bytes<float>({frames, 17, 3}, v));
  }
  ImportRequest request(const std::string& output) const {
    ImportRequest r = request_for({dir.file("src")}, dir.file(output));
    r.resume = true;
    r.checkpoint_files = 16;  // windows of 8 files (2 threads): a checkpoint every other window
    return r;
  }
};

void expect_same_corpus(const Written& got, const Written& want) {
  EXPECT_EQ(got.names, want.names);
  EXPECT_EQ(got.texts, want.texts);
  EXPECT_EQ(got.fps, want.fps);
  EXPECT_EQ(got.offsets, want.offsets);
  EXPECT_EQ(got.skeleton, want.skeleton);
  EXPECT_EQ(got.joints, want.joints);
  EXPECT_EQ(got.error_names, want.error_names);
  EXPECT_EQ(got.error_reasons, want.error_reasons);
  EXPECT_EQ(got.notes, want.notes);
  EXPECT_EQ(got.texts_all, want.texts_all);
}

// Runs `request` in a child process that SIGKILLs itself once `kill_at`
// files of the walk are read: no destructor, flush or cleanup runs.
void import_killed_after(ImportRequest request, int64_t kill_at) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    request.after_files = [kill_at](int64_t done) {
      if (done >= kill_at) raise(SIGKILL);
    };
    try {
      run_import(request);
    } catch (...) {
    }
    _exit(3);  // finished without being killed
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child status " << status;
}

TEST(ImportResume, KilledImportsResumeToTheUninterruptedCorpus) {
  ResumeSources src;
  ImportRequest plain = request_for({src.dir.file("src")}, src.dir.file("whole.h5"));
  run_import(plain);
  const Written whole = read_written(src.dir.file("whole.h5"));
  ASSERT_EQ(whole.texts_all.size(), whole.names.size());  // m021's two captions
  ASSERT_EQ(whole.error_names.size(), 5u);

  // Killed after the first window (before any checkpoint past the file's
  // creation), after a window following a checkpoint (its files lost), and
  // after the last window, before the commit.
  const std::vector<std::pair<int64_t, int64_t>> kill_at_and_done = {{8, 0}, {24, 16}, {40, 32}};
  for (const auto& [kill_at, done] : kill_at_and_done) {
    SCOPED_TRACE("killed after " + std::to_string(kill_at) + " files");
    const std::string out = "resumed" + std::to_string(kill_at) + ".h5";
    import_killed_after(src.request(out), kill_at);
    const std::string partial = partial_path(src.dir.file(out));
    ASSERT_TRUE(fs::exists(partial));
    EXPECT_FALSE(fs::exists(src.dir.file(out)));
    const std::optional<ResumeRecord> record = read_resume_record(src.dir.file(out));
    ASSERT_TRUE(record);
    EXPECT_EQ(record->done, done);
    if (done > 0) {
      // A readable corpus holding the good files among the first `done`.
      const CorpusReader reader = CorpusReader::open(partial);
      std::vector<std::string> want;
      for (const std::string& name : whole.names)
        if (std::stoi(name.substr(1)) < done) want.push_back(name);
      EXPECT_EQ(reader.names(), want);
    }
    const ImportSummary s = run_import(src.request(out));
    EXPECT_EQ(s.resumed_files, done);
    EXPECT_EQ(s.sequences, static_cast<int64_t>(whole.names.size()));
    EXPECT_EQ(s.failures.size(), whole.error_names.size());
    EXPECT_FALSE(fs::exists(partial));
    expect_same_corpus(read_written(src.dir.file(out)), whole);
  }
}

// What a checkpoint interrupted before its record leaves: tables longer
// than the record counts, a dataset it does not list, frames past the
// recorded sequences. The resumed import cuts them back and redoes the files.
TEST(ImportResume, AnInterruptedCheckpointFallsBackToTheRecord) {
  ResumeSources src;
  run_import(request_for({src.dir.file("src")}, src.dir.file("whole.h5")));
  import_killed_after(src.request("c.h5"), 24);
  const std::string partial = partial_path(src.dir.file("c.h5"));
  {
    Hdf5Lock lock;
    const H5Handle file(H5Fopen(partial.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    ASSERT_TRUE(file);
    const std::vector<std::string> names = read_string_dataset(file.get(), "names", partial, nullptr);
    std::vector<std::string> longer = names;
    longer.push_back("stray");
    grow_string_dataset(file.get(), "names", longer, names.size(), partial);
    // m005's caption is before the record, m021's two after it: /texts is
    // recorded, /texts_all is not.
    std::vector<std::string> texts = read_string_dataset(file.get(), "texts", partial, nullptr);
    texts.push_back("stray caption");
    grow_string_dataset(file.get(), "texts", texts, texts.size() - 1, partial);
    grow_string_dataset(file.get(), kTextsAll, texts, 0, partial);
    const H5Handle joints(H5Dopen2(file.get(), "joints", H5P_DEFAULT));
    const std::vector<hsize_t> shape = dataset_shape(joints.get());
    const hsize_t more[3] = {shape[0] + 5, shape[1], 3};
    ASSERT_GE(H5Dset_extent(joints.get(), more), 0);
  }
  EXPECT_EQ(read_resume_record(src.dir.file("c.h5"))->done, 16);
  const ImportSummary s = run_import(src.request("c.h5"));
  EXPECT_EQ(s.resumed_files, 16);
  expect_same_corpus(read_written(src.dir.file("c.h5")), read_written(src.dir.file("whole.h5")));
}

// Where a string of a partial file lies: the global heap object holding its
// bytes is (index u16, references u16, reserved u32, size u64, bytes) in a
// collection that starts with "GCOL", and a dataset refers to it as (length
// u32, collection address u64, index u32). The offset of the string's bytes
// (not one inside a longer string), and of the reference to them.
size_t heap_object_of(const std::string& bytes, const std::string& value) {
  for (size_t at = bytes.find(value); at != std::string::npos; at = bytes.find(value, at + 1)) {
    uint64_t size = 0;
    if (at >= 16) std::memcpy(&size, bytes.data() + at - 8, 8);
    if (size == value.size()) return at;
  }
  return std::string::npos;
}

size_t heap_reference_of(const std::string& bytes, const std::string& value) {
  const size_t at = heap_object_of(bytes, value);
  if (at == std::string::npos) return at;
  uint16_t index = 0;
  std::memcpy(&index, bytes.data() + at - 16, 2);
  // HDF5 addresses count from the superblock, after the partial file's user block.
  const uint64_t collection = bytes.rfind("GCOL", at) - kResumeUserBlockBytes;
  const uint32_t length = static_cast<uint32_t>(value.size()), index32 = index;
  char reference[16];
  std::memcpy(reference, &length, 4);
  std::memcpy(reference + 4, &collection, 8);
  std::memcpy(reference + 12, &index32, 4);
  return bytes.find(std::string(reference, 16));
}

// A heap index past its collection's objects: libhdf5 1.10 reads far outside
// the collection and crashes (see test_untrusted_hdf5.cpp).
void damage_heap_reference(const std::string& path, const std::string& value) {
  std::string bytes = kpe_test::read_file_bytes(path);
  const size_t reference = heap_reference_of(bytes, value);
  ASSERT_NE(reference, std::string::npos) << value;
  const uint32_t index = 0x7fffffff;
  std::memcpy(bytes.data() + reference + 12, &index, 4);
  write_file(path, bytes);
}

// The first byte of a string's heap object made one that is never UTF-8.
void damage_string_bytes(const std::string& path, const std::string& value) {
  std::string bytes = kpe_test::read_file_bytes(path);
  const size_t at = heap_object_of(bytes, value);
  ASSERT_NE(at, std::string::npos) << value;
  bytes[at] = '\xff';
  write_file(path, bytes);
}

// A resume reads the partial file in a contained child, copying what its
// record counts: a partial file whose heap would crash libhdf5 fails, the
// process lives on, and the file is kept as it was.
TEST(ImportResume, ReopeningADamagedPartialFileIsContained) {
  ResumeSources src;
  import_killed_after(src.request("c.h5"), 24);
  const std::string partial = partial_path(src.dir.file("c.h5"));
  damage_heap_reference(partial, "m001");
  const std::string damaged = kpe_test::read_file_bytes(partial);
  kpe_test::expect_mentions(
      kpe_test::error_of([&] { CorpusWriter::reopen_resumable(src.dir.file("c.h5"), false); }),
      {partial + ": damaged HDF5 file (the HDF5 library crashed reading dataset '/names'"});
  EXPECT_EQ(kpe_test::read_file_bytes(partial), damaged);
  EXPECT_FALSE(fs::exists(resumed_copy_path(src.dir.file("c.h5"))));
}

// `kpe import --resume` on a partial file damaged where a killed run cannot
// damage it but a disk can, its strings: one line naming the file and the
// problem, exit status 1, the folder as it was. The sound file resumes to
// the uninterrupted corpus.
TEST(ImportResume, ADamagedPartialFileFailsInOneLine) {
  ResumeSources src;
  run_import(request_for({src.dir.file("src")}, src.dir.file("whole.h5")));
  import_killed_after(src.request("c.h5"), 24);
  const std::string partial = partial_path(src.dir.file("c.h5"));
  const std::string sound = kpe_test::read_file_bytes(partial);
  const std::string resume =
      "import " + src.dir.file("src") + " -o " + src.dir.file("c.h5") + " --resume --quiet --no-sanity";
  const std::vector<std::pair<void (*)(const std::string&, const std::string&), std::string>> damages = {
      {damage_heap_reference, partial + ": damaged HDF5 file (the HDF5 library crashed reading"},
      {damage_string_bytes, partial + ": dataset '/names' entry 1 is not valid UTF-8"}};
  for (const auto& [damage, message] : damages) {
    SCOPED_TRACE(message);
    write_file(partial, sound);
    damage(partial, "m001");
    std::vector<std::string> before = src.dir.entries();
    // The killed run's lock file, which the next run takes over and removes.
    std::erase(before, ".c.h5.lock");
    const kpe_test::CliRun run = kpe_test::run_kpe(src.dir, resume);
    EXPECT_EQ(run.status, 1);
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_NE(run.err.find(message), std::string::npos) << run.err;
    std::vector<std::string> after = src.dir.entries();
    std::sort(before.begin(), before.end());
    std::sort(after.begin(), after.end());
    EXPECT_EQ(after, before);
  }
  write_file(partial, sound);
  const kpe_test::CliRun run = kpe_test::run_kpe(src.dir, resume);
  ASSERT_EQ(run.status, 0) << run.err;
  expect_same_corpus(read_written(src.dir.file("c.h5")), read_written(src.dir.file("whole.h5")));
}

TEST(ImportResume, AnotherImportIsRefusedAndItsPartialFileKept) {
  ResumeSources src;
  import_killed_after(src.request("c.h5"), 24);
  const std::string partial = partial_path(src.dir.file("c.h5"));
  const std::string before = kpe_test::read_file_bytes(partial);
  src.write_source(3, 4);  // one more frame: another file
  kpe_test::expect_mentions(kpe_test::error_of([&] { run_import(src.request("c.h5")); }),
                            {"c.h5.partial", "another import", "source 'm003'"});
  src.write_source(3, 3 + 3 % 7);
  ImportRequest other_rate = src.request("c.h5");
  other_rate.options.fps = 25.0;
  kpe_test::expect_mentions(kpe_test::error_of([&] { run_import(other_rate); }),
                            {"c.h5.partial", "another import", "fps from the files", "fps 25"});
  EXPECT_EQ(kpe_test::read_file_bytes(partial), before);
  EXPECT_FALSE(fs::exists(src.dir.file("c.h5")));
}

TEST(ImportResume, NothingToResumeStartsAndCommitsAPartialFile) {
  ResumeSources src;
  run_import(request_for({src.dir.file("src")}, src.dir.file("whole.h5")));
  const ImportSummary s = run_import(src.request("c.h5"));
  EXPECT_EQ(s.resumed_files, 0);
  EXPECT_FALSE(fs::exists(partial_path(src.dir.file("c.h5"))));
  expect_same_corpus(read_written(src.dir.file("c.h5")), read_written(src.dir.file("whole.h5")));
}

TEST(ImportResume, WithoutResumeAPartialFileIsLeftOrForcedAway) {
  ResumeSources src;
  import_killed_after(src.request("c.h5"), 24);
  const std::string partial = partial_path(src.dir.file("c.h5"));
  const std::string before = kpe_test::read_file_bytes(partial);
  const ImportSummary s = run_import(request_for({src.dir.file("src")}, src.dir.file("c.h5")));
  ASSERT_TRUE(s.partial_left);
  kpe_test::expect_mentions(*s.partial_left, {"c.h5.partial", "--resume", "--force"});
  EXPECT_EQ(kpe_test::read_file_bytes(partial), before);
  ImportRequest forced = request_for({src.dir.file("src")}, src.dir.file("c.h5"));
  forced.force = true;
  EXPECT_FALSE(run_import(forced).partial_left);
  EXPECT_FALSE(fs::exists(partial));
}

TEST(ImportRecordings, AllBvhSamplesInOneCorpusAtTheirOwnRates) {
  const fs::path bvh = kpe_test::shared_dir() / "motion-samples" / "bvh";
  if (!fs::exists(bvh / "bandai-namco")) GTEST_SKIP() << "no " << bvh;
  TempDir dir;
  ImportRequest r = request_for({(bvh / "bandai-namco").string(), (bvh / "cmu").string()}, dir.file("c.h5"));
  r.check_plausibility = true;  // real bodies: every one passes
  const ImportSummary s = run_import(r);
  EXPECT_TRUE(s.failures.empty()) << s.failures.front().reason;
  EXPECT_EQ(s.sequences, 177);
  const Written w = read_written(dir.file("c.h5"));
  EXPECT_EQ(w.skeleton, "kp15");
  ASSERT_EQ(w.names.size(), 177u);
  EXPECT_EQ(w.names[0], "dataset-1_bow_active_001");
  EXPECT_EQ(w.names[174], "01_01");
  for (size_t n = 0; n < 174; ++n) EXPECT_EQ(w.fps[n], 30.0) << w.names[n];
  for (size_t n = 174; n < 177; ++n) EXPECT_EQ(w.fps[n], 120.0) << w.names[n];
  // One per distinct guess (centimetres, CMU units) and the up axis, once.
  ASSERT_EQ(w.notes.size(), 3u);
  kpe_test::expect_mentions(w.notes[0], {"as cm"});
  EXPECT_EQ(w.notes[1], kBvhUpNote);
  kpe_test::expect_mentions(w.notes[2], {"as cmu", "0.056444"});
  // People are 1.4-2 m tall: in the first frame of every clip, dashes and
  // crouches included, the head is 1-2.1 m above the lower foot (a wrong
  // unit is off by 5.6 times or more).
  for (size_t n = 0; n < 177; ++n) {
    const double head = w.at(n, 0, index(Joint::head))[2];
    const double foot = std::min(w.at(n, 0, index(Joint::left_foot))[2], w.at(n, 0, index(Joint::right_foot))[2]);
    EXPECT_GT(head - foot, 1.0) << w.names[n];
    EXPECT_LT(head - foot, 2.1) << w.names[n];
  }
}

TEST(ImportRecordings, HumanMl3dClipsWithTheirCaptions) {
  const fs::path clips = kpe_test::shared_dir() / "motion-samples" / "humanml3d";
  if (!fs::exists(clips)) GTEST_SKIP() << "no " << clips;
  TempDir dir;
  ImportRequest r = request_for({clips.string()}, dir.file("c.h5"));
  r.check_plausibility = true;
  EXPECT_TRUE(run_import(r).failures.empty());
  const Written w = read_written(dir.file("c.h5"));
  ASSERT_EQ(w.names, (std::vector<std::string>{"000000", "012314"}));
  EXPECT_EQ(w.notes, std::vector<std::string>{kHumanml3dArraysNote});
  EXPECT_EQ(w.skeleton, "humanml3d");
  EXPECT_EQ(w.fps, (std::vector<double>{20.0, 20.0}));
  const std::vector<std::string> lines = kpe_test::read_lines(clips / "000000.txt");
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(w.texts[0], lines[0].substr(0, lines[0].find('#')));
  EXPECT_EQ(w.texts[1], "");
  // The same frames as the .npy, y up turned to z up.
  for (size_t n = 0; n < 2; ++n) {
    const NpyArray<float> a = read_npy_file<float>((clips / (w.names[n] + ".npy")).string());
    ASSERT_EQ(a.shape[0], w.offsets[n + 1] - w.offsets[n]);
    for (int64_t t = 0; t < a.shape[0]; t += 13)
      for (int j = 0; j < 22; ++j) {
        const float* src = a.data.data() + (t * 22 + j) * 3;
        expect_point(w.at(n, t, j), z_up({src[0], src[1], src[2]}), 0);
      }
  }
}

}  // namespace
}  // namespace kpe
