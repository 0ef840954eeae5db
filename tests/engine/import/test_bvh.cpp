// BVH import: forward kinematics of hand-written files against positions
// computed by hand, Frame Time rounding, every parse error with its message,
// units (joint maps: test_joint_map.cpp), and, when ../shared exists, physical facts of the real recordings once
// they are in KP form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/import/bvh_fk.h"
#include "engine/import/bvh_parser.h"
#include "engine/import/bvh_units.h"
#include "engine/import/joint_map.h"
#include "engine/kp/catalog.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/conform.h"
#include "engine/motion/skeleton.h"
#include "tests/engine/import/bvh_test_files.h"
#include "tests/support/engine_test_support.h"

namespace {

using kpe::Joint;
using kpe_test::chain_bvh;
using kpe_test::expect_input_error;
using kpe_test::kZeros;

using Vec3 = std::array<double, 3>;

void expect_position(const std::vector<float>& world, int frame, int joint, int joints, const Vec3& expected) {
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(world[(frame * joints + joint) * 3 + k], expected[k], 1e-5 * std::max(1.0, std::fabs(expected[k])))
        << "frame " << frame << " joint " << joint << " axis " << k;
}

TEST(BvhParse, HierarchyAndChannels) {
  const kpe::BvhMotion m = kpe::parse_bvh(chain_bvh("Xrotation Yrotation Zrotation", {kZeros}), "chain.bvh");
  ASSERT_EQ(m.joints.size(), 4u);
  EXPECT_EQ(m.joint_names(), (std::vector<std::string>{"root", "mid", "tip", "tip_End"}));
  EXPECT_EQ(m.joints[0].parent, -1);
  EXPECT_EQ(m.joints[1].parent, 0);
  EXPECT_EQ(m.joints[3].parent, 2);
  EXPECT_TRUE(m.joints[3].end_site);
  EXPECT_EQ(m.columns, 12);
  EXPECT_EQ(m.joints[1].first_column, 6);
  EXPECT_EQ(m.joints[2].first_column, 9);
  EXPECT_EQ(m.frames, 1);
  EXPECT_EQ(m.fps, 30.0);
  EXPECT_EQ(m.joints[2].channels[0], kpe::BvhChannel::x_rotation);
}

TEST(BvhParse, CrLfAndSeveralRoots) {
  std::string text = chain_bvh("Xrotation Yrotation Zrotation", {std::string("@")});
  text.insert(text.find("MOTION"), "ROOT second\n{\n  OFFSET 7 0 0\n  CHANNELS 3 Yrotation Xrotation Zrotation\n}\n");
  text.replace(text.find("@"), 1, "0 0 0 0 0 0 0 0 0 0 0 0 0 90 0");
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const kpe::BvhMotion m = kpe::parse_bvh(crlf, "crlf.bvh");
  ASSERT_EQ(m.joints.size(), 5u);
  EXPECT_EQ(m.joints[4].name, "second");
  EXPECT_EQ(m.joints[4].parent, -1);
  EXPECT_EQ(m.columns, 15);
  EXPECT_EQ(m.fps, 30.0);
  const std::vector<float> w = kpe::bvh_world_positions(m);
  expect_position(w, 0, 3, 5, {1, 2, 3});
  expect_position(w, 0, 4, 5, {7, 0, 0});
}

TEST(BvhForwardKinematics, HandComputedChain) {
  // Rz(90): x -> y, y -> -x. Rx(90): y -> z, z -> -y. Ry(90): z -> x, x -> -z.
  const kpe::BvhMotion m = kpe::parse_bvh(
      chain_bvh("Xrotation Yrotation Zrotation",
                {
                    "0 0 0 0 0 0   0 0 0   0 0 0",       // rest
                    "10 20 30 90 0 0   0 0 0   0 0 0",   // translated root turned 90 about z
                    "0 0 0 0 0 0   90 90 0   0 0 0",     // mid: Rz(90) * Rx(90)
                    "0 0 0 0 0 0   0 0 0   90 90 0",     // tip: Rx(90) * Ry(90)
                    "0 0 0 0 0 0   30 0 0   0 0 0",      // mid: Rz(30)
                    "0 0 0 0 0 0   390 0 0   0 0 -270",  // whole turns: Rz(30); tip Rz(90)
                }),
      "chain.bvh");
  const std::vector<float> w = kpe::bvh_world_positions(m);
  const int J = 4;
  expect_position(w, 0, 0, J, {0, 0, 0});
  expect_position(w, 0, 1, J, {1, 0, 0});
  expect_position(w, 0, 2, J, {1, 2, 0});
  expect_position(w, 0, 3, J, {1, 2, 3});
  // Root at (10, 20, 30), turned: mid = root + (0, 1, 0), tip = mid + (-2, 0, 0).
  expect_position(w, 1, 0, J, {10, 20, 30});
  expect_position(w, 1, 1, J, {10, 21, 30});
  expect_position(w, 1, 2, J, {8, 21, 30});
  expect_position(w, 1, 3, J, {8, 21, 33});
  // Rz Rx (0, 2, 0) = Rz (0, 0, 2) = (0, 0, 2); Rz Rx (0, 0, 3) = Rz (0, -3, 0) = (3, 0, 0).
  expect_position(w, 2, 2, J, {1, 0, 2});
  expect_position(w, 2, 3, J, {4, 0, 2});
  // Rx Ry (0, 0, 3) = Rx (3, 0, 0) = (3, 0, 0).
  expect_position(w, 3, 2, J, {1, 2, 0});
  expect_position(w, 3, 3, J, {4, 2, 0});
  const double c30 = std::sqrt(3.0) / 2.0, s30 = 0.5;
  expect_position(w, 4, 2, J, {1 - 2 * s30, 2 * c30, 0});
  expect_position(w, 5, 2, J, {1 - 2 * s30, 2 * c30, 0});
  // tip Rz(-270) = Rz(90) leaves its z-offset End Site at tip + (0, 0, 3).
  expect_position(w, 5, 3, J, {1 - 2 * s30, 2 * c30, 3});
}

TEST(BvhForwardKinematics, RotationOrderMatters) {
  // The same angles (Z 90, X 90, Y 0) on the tip in two channel orders:
  // ZXY: Rz Rx (0, 0, 3) = Rz (0, -3, 0) = (3, 0, 0);
  // XYZ: Rx Rz (0, 0, 3) = Rx (0, 0, 3) = (0, -3, 0).
  const std::vector<float> zxy = kpe::bvh_world_positions(kpe::parse_bvh(
      chain_bvh("Zrotation Xrotation Yrotation", {"0 0 0 0 0 0  0 0 0  90 90 0"}), "zxy.bvh"));
  const std::vector<float> xyz = kpe::bvh_world_positions(kpe::parse_bvh(
      chain_bvh("Xrotation Yrotation Zrotation", {"0 0 0 0 0 0  0 0 0  90 0 90"}), "xyz.bvh"));
  expect_position(zxy, 0, 3, 4, {4, 2, 0});
  expect_position(xyz, 0, 3, 4, {1, -1, 0});
}

TEST(BvhForwardKinematics, PositionChannelsAreTheLocalTranslation) {
  // A child with 6 channels is placed by its position channels, not OFFSET.
  const std::string text =
      "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\n"
      " JOINT b\n {\n  OFFSET 5 5 5\n  CHANNELS 6 Zrotation Yposition Xposition Xrotation Zposition Yrotation\n"
      "  End Site\n  {\n   OFFSET 1 0 0\n  }\n }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.0083333\n"
      "1 2 3 0 0 90   0 4 0 0 0 0\n";
  const kpe::BvhMotion m = kpe::parse_bvh(text, "six.bvh");
  EXPECT_EQ(m.fps, 120.0);
  const std::vector<float> w = kpe::bvh_world_positions(m);
  // a at (1, 2, 3), turned Rz(90); b's translation (0, 4, 0) -> (-4, 0, 0).
  expect_position(w, 0, 1, 3, {-3, 2, 3});
  // End Site (1, 0, 0) through Rz(90) -> (0, 1, 0).
  expect_position(w, 0, 2, 3, {-3, 3, 3});
}

TEST(BvhForwardKinematics, BlocksAndRangesAgree) {
  // More frames than one block, with a range starting mid-file.
  std::vector<std::string> frames;
  for (int t = 0; t < 150; ++t)
    frames.push_back(std::to_string(t) + " 0 0 " + std::to_string(t * 7 % 360) + " 0 0  0 0 0  0 0 0");
  const kpe::BvhMotion m = kpe::parse_bvh(chain_bvh("Xrotation Yrotation Zrotation", frames), "long.bvh");
  const std::vector<float> all = kpe::bvh_world_positions(m);
  std::vector<float> part(80 * 4 * 3);
  kpe::bvh_world_positions(m, 65, 80, part.data());
  for (int t = 0; t < 150; ++t) {
    const double a = (t * 7 % 360) * M_PI / 180.0;
    // tip = root + Rz(a) (1, 2, 0)
    expect_position(all, t, 2, 4, {t + std::cos(a) - 2 * std::sin(a), std::sin(a) + 2 * std::cos(a), 0});
  }
  for (size_t i = 0; i < part.size(); ++i) EXPECT_EQ(part[i], all[65 * 12 + i]) << i;
}

TEST(BvhParse, FrameTimeRounding) {
  EXPECT_EQ(kpe::fps_from_frame_time(0.0333333), 30.0);
  EXPECT_EQ(kpe::fps_from_frame_time(0.0083333), 120.0);
  EXPECT_EQ(kpe::fps_from_frame_time(0.0166667), 60.0);
  EXPECT_EQ(kpe::fps_from_frame_time(0.04), 25.0);
  // 29.97 fps is 0.1% from 30: kept.
  EXPECT_NEAR(kpe::fps_from_frame_time(1.0 / 29.97), 29.97, 1e-9);
  EXPECT_NEAR(kpe::fps_from_frame_time(0.033), 1.0 / 0.033, 1e-9);
}

TEST(BvhParse, Errors) {
  // Line 22 is `Frames:`, 24 the first frame line.
  std::string truncated = chain_bvh("Xrotation Yrotation Zrotation", {kZeros, kZeros});
  truncated.replace(truncated.find("Frames: 2"), 9, "Frames: 3");
  expect_input_error(truncated, "bad.bvh:26: truncated: 2 frame lines of the 3 that Frames: declares");

  expect_input_error(chain_bvh("Xrotation Yrotation Zrotation", {kZeros, "0 0 0 0 0 0 0 0 0 0 0"}),
                     "bad.bvh:25: frame 1 has 11 values, expected 12");
  expect_input_error(chain_bvh("Xrotation Yrotation Zrotation", {kZeros + " 0"}),
                     "bad.bvh:24: frame 0 has more than the 12 values the hierarchy's channels need");
  expect_input_error(chain_bvh("Xrotation Yrotation Zrotation", {"0 0 0 0 nan 0 0 0 0 0 0 0"}),
                     "bad.bvh:24: frame 0: non-finite value 'nan' in column 4");
  expect_input_error(chain_bvh("Xrotation Yrotation Zrotation", {kZeros, "0 0 0 0 0 0 0 0 0 0 0 -inf"}),
                     "bad.bvh:25: frame 1: non-finite value '-inf' in column 11");
  expect_input_error(chain_bvh("Xrotation Yrotation Zrotation", {"0 0 0 0 0 0 0 x1 0 0 0 0"}),
                     "bad.bvh:24: frame 0: 'x1' is not a number");
  expect_input_error(chain_bvh("Xrotation Yrotation Zrotation", {kZeros, kZeros}) + kZeros + "\n",
                     "bad.bvh:26: more frame lines than the 2 that Frames: declares");
  // Channel counts: line 13 holds the tip's CHANNELS.
  expect_input_error(chain_bvh("Xrotation Yrotation", {kZeros}),
                     "bad.bvh:14: joint 'tip': CHANNELS 3 lists 2 channels, then 'End'");
  std::string four = chain_bvh("Xrotation Yrotation Zrotation", {kZeros});
  four.replace(four.find("CHANNELS 3 X"), 10, "CHANNELS 4");
  expect_input_error(four, "bad.bvh:13: joint 'tip': CHANNELS 4 (expected 3 rotations or 6 positions and rotations)");
  expect_input_error(chain_bvh("Xposition Yposition Zposition", {kZeros}),
                     "bad.bvh:13: joint 'tip': CHANNELS 3 must hold X, Y and Z rotations");
  expect_input_error(chain_bvh("Xrotation Xrotation Zrotation", {kZeros}),
                     "bad.bvh:13: joint 'tip': channel 'Xrotation' repeated");
  // Values in the hierarchy.
  std::string nan_offset = chain_bvh("Xrotation Yrotation Zrotation", {kZeros});
  nan_offset.replace(nan_offset.find("OFFSET 0 2 0"), 12, "OFFSET 0 inf 0");
  expect_input_error(nan_offset, "bad.bvh:12: joint 'tip' OFFSET: non-finite value 'inf'");
  // Keywords.
  std::string unknown = chain_bvh("Xrotation Yrotation Zrotation", {kZeros});
  unknown.replace(unknown.find("JOINT tip"), 9, "BONE tip");
  expect_input_error(unknown, "bad.bvh:10: joint 'mid': unknown keyword 'BONE'");
  expect_input_error("HIERARCHY\nMOTION\nFrames: 0\nFrame Time: 0.1\n", "bad.bvh:2: empty hierarchy (no ROOT joint)");
  expect_input_error("", "bad.bvh:1: file start: expected 'HIERARCHY', found end of file");
  std::string no_time = chain_bvh("Xrotation Yrotation Zrotation", {kZeros});
  no_time.replace(no_time.find("Frame Time: 0.0333333"), 21, "Frame Time: 0");
  expect_input_error(no_time, "bad.bvh:23: Frame Time: 0 is not positive");
}

TEST(BvhParse, ReadsFiles) {
  const auto path = std::filesystem::temp_directory_path() / "kpe_test_bvh_read.bvh";
  {
    std::ofstream out(path, std::ios::binary);
    out << chain_bvh("Xrotation Yrotation Zrotation", {kZeros, kZeros});
  }
  EXPECT_EQ(kpe::read_bvh(path).frames, 2);
  std::filesystem::remove(path);
  EXPECT_THROW(kpe::read_bvh(path), kpe::InputError);
}

TEST(BvhUnits, GuessesThePlausibleHeight) {
  EXPECT_EQ(kpe::guess_units(1.7).unit, "m");
  EXPECT_EQ(kpe::guess_units(170.0).unit, "cm");
  EXPECT_EQ(kpe::guess_units(1700.0).unit, "mm");
  EXPECT_EQ(kpe::guess_units(67.0).unit, "in");
  EXPECT_EQ(kpe::guess_units(30.0).unit, "cmu");
  EXPECT_EQ(kpe::guess_units(30.0).metres_per_unit, 0.056444);
  EXPECT_EQ(kpe::guess_units(30.0).height_units, 30.0);
  EXPECT_EQ(kpe::guess_units(110.0).unit, "cm");  // a child
}

TEST(BvhUnits, StandingHeightFollowsTheBones) {
  // Head End Site 3 above the tip, tip 2 from mid, mid 1 from the root: the
  // path from the head's End Site to the root is 6 (feet stand in for the root).
  const kpe::BvhMotion m = kpe::parse_bvh(chain_bvh("Xrotation Yrotation Zrotation", {kZeros}), "chain.bvh");
  kpe::KpSelection sel{&kpe::skeleton_by_name("kp15"), std::vector<int>(15, 0)};
  sel.source_index[kpe::index(Joint::head)] = 2;
  sel.source_index[kpe::index(Joint::left_foot)] = 0;
  sel.source_index[kpe::index(Joint::right_foot)] = 1;
  EXPECT_DOUBLE_EQ(kpe::bvh_standing_height(m, sel), 0.5 * (6.0 + 5.0));
}

// --- real recordings ----------------------------------------------------------

std::filesystem::path bvh_dir() { return kpe_test::shared_dir() / "motion-samples" / "bvh"; }

std::vector<std::filesystem::path> bvh_files(const std::string& folder, const std::string& prefix = "") {
  std::vector<std::filesystem::path> files;
  const auto dir = bvh_dir() / folder;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".bvh" && e.path().filename().string().rfind(prefix, 0) == 0) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// A recording in KP form: the KP joints gathered, conformed (metres, z up, 30 fps).
struct KpRecording {
  const kpe::Skeleton* skeleton;
  kpe::UnitGuess units;
  std::string naming;
  std::vector<float> kp17;  // [T30, 17, 3]
  int64_t frames() const { return static_cast<int64_t>(kp17.size() / (kpe::kNumJoints * 3)); }
  const float* at(int64_t t, Joint j) const { return kp17.data() + (t * kpe::kNumJoints + kpe::index(j)) * 3; }
};

KpRecording import(const std::filesystem::path& path) {
  const kpe::BvhMotion m = kpe::read_bvh(path);
  const std::vector<std::string> names = m.joint_names();
  const kpe::JointMap map = kpe::joint_map_by_name(names, path.string());
  const kpe::KpSelection sel = kpe::select_kp_joints(map, names, path.string());
  KpRecording r{sel.skeleton, kpe::guess_units(kpe::bvh_standing_height(m, sel)), map.naming, {}};
  const std::vector<float> world = kpe::bvh_world_positions(m);
  const std::vector<float> kp = kpe::gather_kp_joints(sel, world.data(), m.frames, static_cast<int>(m.joints.size()));
  r.kp17 = kpe::conform_sequence(*sel.skeleton, kp.data(), m.frames, static_cast<int>(sel.source_index.size()),
                                 {m.fps, kpe::UpAxis::y, r.units.metres_per_unit});
  return r;
}

// On the first frame (standing, or CMU's T-pose) the head is a person's
// height above the feet in KP form (metres, z up): units and up axis right.
void expect_upright(const KpRecording& r, const std::filesystem::path& f) {
  const double feet = std::min(r.at(0, Joint::left_foot)[2], r.at(0, Joint::right_foot)[2]);
  const double head = r.at(0, Joint::head)[2] - feet;
  EXPECT_GT(head, 1.0) << f;
  EXPECT_LT(head, 2.2) << f;
  EXPECT_GT(r.at(0, Joint::pelvis)[2] - feet, 0.5) << f;
}

TEST(BvhRecordings, EveryFileImportsWithoutAMap) {
  const auto bandai = bvh_files("bandai-namco");
  const auto cmu = bvh_files("cmu");
  if (bandai.empty() && cmu.empty()) GTEST_SKIP() << "no " << bvh_dir();
  EXPECT_EQ(bandai.size(), 174u);
  for (const auto& f : bandai) {
    const KpRecording r = import(f);
    EXPECT_EQ(r.naming, "bandai-namco") << f;
    EXPECT_EQ(r.units.unit, "cm") << f << " height " << r.units.height_units;
    EXPECT_EQ(r.skeleton->name, "kp15") << f;
    expect_upright(r, f);
  }
  ASSERT_EQ(cmu.size(), 3u);
  for (const auto& f : cmu) {
    const KpRecording r = import(f);
    EXPECT_EQ(r.naming, f.stem() == "01_01" ? "cmu" : "cmu-anatomical") << f;
    EXPECT_EQ(r.units.unit, "cmu") << f << " height " << r.units.height_units;
    EXPECT_EQ(kpe::read_bvh(f).fps, 120.0);
    expect_upright(r, f);
  }
}

// Forward kinematics written plainly in double precision (4x4-free: a 3x3
// rotation and a position per joint, std::sin/std::cos), as the reference
// for the block-vectorised float path on real files.
std::vector<double> reference_positions(const kpe::BvhMotion& m, int64_t frame) {
  using M3 = std::array<double, 9>;
  const size_t J = m.joints.size();
  std::vector<M3> rot(J);
  std::vector<double> pos(J * 3);
  const float* row = m.frame(frame);
  for (size_t j = 0; j < J; ++j) {
    const kpe::BvhJoint& joint = m.joints[j];
    M3 parent_rot = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double parent_pos[3] = {0, 0, 0};
    if (joint.parent >= 0) {
      parent_rot = rot[joint.parent];
      for (int k = 0; k < 3; ++k) parent_pos[k] = pos[joint.parent * 3 + k];
    }
    double t[3] = {joint.offset[0], joint.offset[1], joint.offset[2]};
    M3 local = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const int ch = static_cast<int>(joint.channels[c]);
      const double v = row[joint.first_column + c];
      if (ch < 3) {
        t[ch] = v;
        continue;
      }
      const double a = v * M_PI / 180.0, co = std::cos(a), si = std::sin(a);
      M3 r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      if (ch == 3) r = {1, 0, 0, 0, co, -si, 0, si, co};
      if (ch == 4) r = {co, 0, si, 0, 1, 0, -si, 0, co};
      if (ch == 5) r = {co, -si, 0, si, co, 0, 0, 0, 1};
      M3 product{};
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l) product[3 * i + k] += local[3 * i + l] * r[3 * l + k];
      local = product;
    }
    M3 world{};
    for (int i = 0; i < 3; ++i) {
      pos[j * 3 + i] = parent_pos[i];
      for (int k = 0; k < 3; ++k) {
        pos[j * 3 + i] += parent_rot[3 * i + k] * t[k];
        for (int l = 0; l < 3; ++l) world[3 * i + k] += parent_rot[3 * i + l] * local[3 * l + k];
      }
    }
    rot[j] = world;
  }
  return pos;
}

TEST(BvhRecordings, ForwardKinematicsMatchesAPlainDoubleEvaluation) {
  std::vector<std::filesystem::path> files = bvh_files("cmu");
  for (const auto& f : bvh_files("bandai-namco", "dataset-1_dance")) files.push_back(f);
  if (files.empty()) GTEST_SKIP() << "no " << bvh_dir();
  for (const auto& f : files) {
    const kpe::BvhMotion m = kpe::read_bvh(f);
    const std::vector<float> w = kpe::bvh_world_positions(m);
    const size_t J = m.joints.size();
    double worst = 0;
    for (int64_t t = 0; t < m.frames; t += 7) {
      const std::vector<double> ref = reference_positions(m, t);
      for (size_t i = 0; i < ref.size(); ++i) worst = std::max(worst, std::fabs(w[t * J * 3 + i] - ref[i]));
    }
    // float32 rounding of positions a few metres from the origin: well under 0.1 mm.
    EXPECT_LT(worst * (f.parent_path().filename() == "cmu" ? 0.056444 : 0.01), 1e-4) << f;
  }
}

struct ClipFacts {
  double forward_share = 0, backward_share = 0;  // share of frames with gvp:fb = +1 / -1
  int foot_sign_changes = 0;                     // of left minus right foot height
  double pelvis_travel = 0;                      // largest distance from the first frame, metres
};

ClipFacts facts_of(const KpRecording& r) {
  kpe::MotionBatch batch;
  batch.append("clip", r.kp17);
  const kpe::Profile profile = kpe::Profile::paper;
  const auto kp = kpe_test::run_cpu(batch, profile, kpe::default_threshold(profile),
                                    kpe::phrase_availability(*r.skeleton, kpe::Catalog::get(profile)));
  const int fb = kpe_test::column(profile, "gvp:fb");
  ClipFacts facts;
  int last_sign = 0;
  for (int64_t t = 0; t < r.frames(); ++t) {
    facts.forward_share += kp.cls(t, fb) == 1;
    facts.backward_share += kp.cls(t, fb) == -1;
    // Heights differing by under 1 cm are a tie, not a change of lead foot.
    const double d = r.at(t, Joint::left_foot)[2] - r.at(t, Joint::right_foot)[2];
    const int sign = std::fabs(d) < 0.01 ? 0 : (d > 0 ? 1 : -1);
    if (sign != 0 && last_sign != 0 && sign != last_sign) ++facts.foot_sign_changes;
    if (sign != 0) last_sign = sign;
    const float* p = r.at(t, Joint::pelvis);
    const float* p0 = r.at(0, Joint::pelvis);
    facts.pelvis_travel = std::max(facts.pelvis_travel, std::hypot(double(p[0] - p0[0]), double(p[1] - p0[1]), double(p[2] - p0[2])));
  }
  facts.forward_share /= r.frames();
  facts.backward_share /= r.frames();
  return facts;
}

TEST(BvhRecordings, WalksGoTheirWayOnAlternatingFeet) {
  const auto forward = bvh_files("bandai-namco", "dataset-1_walk_");
  const auto backward = bvh_files("bandai-namco", "dataset-1_walk-back_");
  if (forward.empty()) GTEST_SKIP() << "no Bandai-Namco walks in " << bvh_dir();
  // People walk at about two steps a second: the lead foot changes at least
  // once per second of walking, and at least twice (the shortest clips last
  // one second, one stride).
  auto expect_alternating = [](const KpRecording& r, const ClipFacts& facts, const std::filesystem::path& f) {
    EXPECT_GE(facts.foot_sign_changes, std::max<int64_t>(2, r.frames() / 30)) << f;
  };
  for (const auto& f : forward) {
    const KpRecording r = import(f);
    const ClipFacts facts = facts_of(r);
    EXPECT_GT(facts.forward_share, 0.6) << f;
    expect_alternating(r, facts, f);
  }
  for (const auto& f : backward) {
    const KpRecording r = import(f);
    const ClipFacts facts = facts_of(r);
    EXPECT_GT(facts.backward_share, 0.6) << f;
    expect_alternating(r, facts, f);
  }
}

TEST(BvhRecordings, BowsAndWavesStayInPlace) {
  auto clips = bvh_files("bandai-namco", "dataset-1_bow_");
  for (const auto& f : bvh_files("bandai-namco", "dataset-1_bye_")) clips.push_back(f);
  if (clips.empty()) GTEST_SKIP() << "no Bandai-Namco bows in " << bvh_dir();
  // Bowing or waving goodbye, a person shifts the pelvis by centimetres (a
  // bow pushes it back a little); a walk covers metres.
  for (const auto& f : clips) EXPECT_LT(facts_of(import(f)).pelvis_travel, 0.5) << f;
}

}  // namespace
