// The BVH reader on crafted files: Frames counts whose values overflow a
// size, hierarchies 40,000 joints deep, 300,000 End Sites, Frame Times of
// absurd rates, and the spellings editors write (a byte order mark, old Mac
// line ends), with forward kinematics of only the joints kept.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine/import/bvh_fk.h"
#include "engine/import/bvh_parser.h"
#include "tests/engine/import/bvh_test_files.h"

namespace {

using kpe_test::chain_bvh;
using kpe_test::expect_input_error;
using kpe_test::kZeros;

std::string with_frames(const std::string& count) {
  std::string text = chain_bvh("Xrotation Yrotation Zrotation", {kZeros});
  return text.replace(text.find("Frames: 1"), 9, "Frames: " + count);
}

// chain_bvh's 12 channels: 2^62 frames make 3 x 2^64 values, which wraps to
// 0; 2^64 / 12 + 1 frames wrap to 8. Either used to size a buffer that the
// frame line then overran.
TEST(BvhHostile, FramesWhoseValuesOverflowAreRefusedBeforeAnythingIsSized) {
  expect_input_error(with_frames("4611686018427387904"),
                     "bad.bvh:22: Frames: 4611686018427387904 is more frames than the 24 bytes after it can hold");
  expect_input_error(with_frames("1537228672809129302"),
                     "bad.bvh:22: Frames: 1537228672809129302 is more frames than the 24 bytes after it can hold");
  expect_input_error(with_frames("9223372036854775807"),
                     "bad.bvh:22: Frames: 9223372036854775807 is more frames than the 24 bytes after it can hold");
  expect_input_error(with_frames("9223372036854775808"), "bad.bvh:22: Frames:: '9223372036854775808' is not a count");
  // Within what the text could hold, a short file is still truncated.
  expect_input_error(with_frames("20"), "bad.bvh:25: truncated: 1 frame lines of the 20 that Frames: declares");
}

// root -> j0 -> j1 -> ... -> j{depth-1} -> End Site, each one unit along x
// from its parent, every rotation zero.
std::string deep_chain(int depth) {
  std::string text = "HIERARCHY\nROOT root\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  for (int d = 0; d < depth; ++d) text += "JOINT j" + std::to_string(d) + "\n{\nOFFSET 1 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n";
  text += "End Site\n{\nOFFSET 1 0 0\n}\n";
  for (int d = 0; d <= depth; ++d) text += "}\n";
  text += "MOTION\nFrames: 2\nFrame Time: 0.04\n";
  for (int f = 0; f < 2; ++f) {
    text += f == 0 ? "0 0 0 0 0 0" : "0 5 0 0 0 0";
    for (int d = 0; d < depth; ++d) text += " 0 0 0";
    text += "\n";
  }
  return text;
}

// 40,000 levels (3 MB) used to overflow the stack of the recursive parser.
TEST(BvhHostile, HierarchyNested40000DeepParsesAndPoses) {
  constexpr int kDepth = 40000;
  const std::string text = deep_chain(kDepth);
  ASSERT_GT(text.size(), 2'000'000u);
  const kpe::BvhMotion m = kpe::parse_bvh(text, "deep.bvh");
  ASSERT_EQ(m.joints.size(), static_cast<size_t>(kDepth + 2));
  EXPECT_EQ(m.joints[kDepth].parent, kDepth - 1);
  EXPECT_TRUE(m.joints[kDepth + 1].end_site);
  EXPECT_EQ(m.columns, 6 + 3 * kDepth);
  const std::vector<int> wanted{kDepth + 1, 0, kDepth / 2};
  const std::vector<float> p = kpe::bvh_joint_positions(m, wanted);
  ASSERT_EQ(p.size(), 2u * 3 * 3);
  EXPECT_EQ(std::vector<float>(p.begin(), p.begin() + 9),
            (std::vector<float>{kDepth + 1, 0, 0, 0, 0, 0, kDepth / 2, 0, 0}));
  EXPECT_EQ(std::vector<float>(p.begin() + 9, p.end()),
            (std::vector<float>{kDepth + 1, 5, 0, 0, 5, 0, kDepth / 2, 5, 0}));
  EXPECT_EQ(kpe::bvh_rest_positions(m)[3 * (kDepth + 1)], kDepth + 1.0f);
}

// The joints asked for, in their order (one of them twice, as a joint map
// may give it), are those of the whole skeleton's positions.
TEST(BvhHostile, PositionsOfTheKeptJointsAreThoseOfTheWholeSkeleton) {
  std::string text = chain_bvh("Zrotation Xrotation Yrotation", {"1 2 3 10 20 30 40 50 60 70 80 90", kZeros});
  text.insert(text.find("MOTION"), "ROOT second\n{\n  OFFSET 7 0 0\n  CHANNELS 3 Yrotation Xrotation Zrotation\n}\n");
  for (const char* frame : {"1 2 3 10 20 30 40 50 60 70 80 90", kZeros.c_str()})
    text.insert(text.find("\n", text.find(frame)), " 15 25 35");
  const kpe::BvhMotion m = kpe::parse_bvh(text, "two.bvh");
  ASSERT_EQ(m.joints.size(), 5u);
  const std::vector<float> all = kpe::bvh_world_positions(m);
  const std::vector<int> wanted{3, 4, 1, 3};
  const std::vector<float> kept = kpe::bvh_joint_positions(m, wanted);
  ASSERT_EQ(kept.size(), 2u * wanted.size() * 3);
  for (int t = 0; t < 2; ++t)
    for (size_t k = 0; k < wanted.size(); ++k)
      for (int r = 0; r < 3; ++r)
        EXPECT_EQ(kept[(t * wanted.size() + k) * 3 + r], all[(t * 5 + wanted[k]) * 3 + r]) << t << " " << k << " " << r;
}

TEST(BvhHostile, ThreeHundredThousandEndSitesOnOneJoint) {
  std::string sites;
  for (int s = 0; s < 300000; ++s) sites += "End Site\n{\nOFFSET 0 0 1\n}\n";
  std::string text = chain_bvh("Xrotation Yrotation Zrotation", {kZeros});
  text.insert(text.find("  JOINT mid"), sites);
  const kpe::BvhMotion m = kpe::parse_bvh(text, "sites.bvh");
  ASSERT_EQ(m.joints.size(), 300004u);
  const std::vector<int> wanted{300003, 300002};  // the tip's End Site, the tip
  EXPECT_EQ(kpe::bvh_joint_positions(m, wanted), (std::vector<float>{1, 2, 3, 1, 2, 0}));
}

TEST(BvhHostile, FrameTimesOfAbsurdRatesAreRefused) {
  const auto with_time = [](const std::string& time) {
    std::string text = chain_bvh("Xrotation Yrotation Zrotation", {kZeros});
    return text.replace(text.find("0.0333333"), 9, time);
  };
  expect_input_error(with_time("1e-320"),
                     "bad.bvh:23: Frame Time: 1e-320 s is inf frames per second, outside the 0.001 to 10000 kpe reads");
  expect_input_error(with_time("0.00001"),
                     "bad.bvh:23: Frame Time: 0.00001 s is 100000 frames per second, outside the 0.001 to 10000 kpe reads");
  expect_input_error(with_time("1e300"),
                     "bad.bvh:23: Frame Time: 1e300 s is 1e-300 frames per second, outside the 0.001 to 10000 kpe reads");
  expect_input_error(with_time("-1e300"), "bad.bvh:23: Frame Time: -1e300 is not positive");
  EXPECT_EQ(kpe::parse_bvh(with_time("0.0001"), "fast.bvh").fps, 10000.0);
  EXPECT_EQ(kpe::parse_bvh(with_time("1000"), "slow.bvh").fps, 0.001);
}

// A NUL in a joint name would cut it wherever it is matched or shown as a
// C string (a fuzz finding: such a file imported with exit 0).
TEST(BvhHostile, JointNameWithANulIsRefused) {
  std::string text = chain_bvh("Xrotation Yrotation Zrotation", {kZeros});
  text.replace(text.find("JOINT mid"), 9, std::string("JOINT m\0id", 10));
  expect_input_error(text, "bad.bvh:6: joint name 'm\\x00id' holds a NUL byte");
}

std::string with_line_ends(const std::string& text, const std::string& end) {
  std::string out;
  for (char c : text) out += c == '\n' ? end : std::string(1, c);
  return out;
}

TEST(BvhHostile, ByteOrderMarkAndEveryLineEndReadAlike) {
  const std::string plain = chain_bvh("Xrotation Yrotation Zrotation", {"0 0 0 0 0 0 0 0 0 0 0 0", "1 2 3 4 5 6 7 8 9 10 11 12"});
  const kpe::BvhMotion expected = kpe::parse_bvh(plain, "plain.bvh");
  for (const std::string& text : {"\xEF\xBB\xBF" + plain, with_line_ends(plain, "\r"), with_line_ends(plain, "\r\n"),
                                  "\xEF\xBB\xBF" + with_line_ends(plain, "\r")}) {
    const kpe::BvhMotion m = kpe::parse_bvh(text, "variant.bvh");
    EXPECT_EQ(m.joints.size(), expected.joints.size());
    EXPECT_EQ(m.values, expected.values);
    EXPECT_EQ(m.frames, 2);
  }
  // Line numbers count CR-only line ends, in the hierarchy and the frames.
  std::string truncated = chain_bvh("Xrotation Yrotation Zrotation", {kZeros, kZeros});
  truncated.replace(truncated.find("Frames: 2"), 9, "Frames: 3");
  expect_input_error(with_line_ends(truncated, "\r"), "bad.bvh:26: truncated: 2 frame lines of the 3 that Frames: declares");
  expect_input_error(with_line_ends(truncated, "\r\n"), "bad.bvh:26: truncated: 2 frame lines of the 3 that Frames: declares");
  std::string unknown = chain_bvh("Xrotation Yrotation Zrotation", {kZeros});
  unknown.replace(unknown.find("JOINT tip"), 9, "BONE tip");
  expect_input_error(with_line_ends(unknown, "\r"), "bad.bvh:10: joint 'mid': unknown keyword 'BONE'");
  // A BOM elsewhere than at the start is content.
  expect_input_error("\n\xEF\xBB\xBFHIERARCHY", R"(bad.bvh:2: file start: expected 'HIERARCHY', found '\ufeffHIERARCHY')");
}

}  // namespace
