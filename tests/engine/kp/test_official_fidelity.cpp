// The `official` profile against the released extraction itself: the classes
// that JOI2KP (kp.py of Foruck/Kinematic-Phrases, torch 1.13 on the CPU)
// computed on the real HumanML3D clips of ../shared/motion-samples, exported
// once by tools/make_released_kp_fixtures.py into tests/data/released_kp/.
// Every cell of every column the clips have joints for must agree: a wrong
// joint, limb, axis or column order in the engine's catalog changes cells
// of a real body's motion. Skips without the shared clips.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "engine/io/npy.h"
#include "engine/kp/catalog.h"
#include "tests/support/engine_test_support.h"

namespace {

using kpe::Joint;
using kpe::kNumJoints;
using kpe::kNumPhrases;

// The released classes of one clip, [frames, 392].
struct ReleasedClasses {
  int64_t frames = 0;
  std::vector<int8_t> kp;
};

// The layout tools/make_released_kp_fixtures.py writes: a text line
// "kp2 FRAMES 392 SHA256", then four cells a byte, each class + 1.
ReleasedClasses read_kp2(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  std::istringstream header(line);
  std::string magic, sha;
  int64_t frames = 0, columns = 0;
  header >> magic >> frames >> columns >> sha;
  ReleasedClasses out;
  if (magic != "kp2" || columns != kNumPhrases || frames <= 0) {
    ADD_FAILURE() << path << ": not a kp2 fixture of 392 columns: " << line;
    return out;
  }
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const int64_t cells = frames * columns;
  if (static_cast<int64_t>(bytes.size()) != (cells + 3) / 4) {
    ADD_FAILURE() << path << ": " << bytes.size() << " bytes of classes for " << cells << " cells";
    return out;
  }
  out.frames = frames;
  out.kp.resize(static_cast<size_t>(cells));
  for (int64_t k = 0; k < cells; ++k)
    out.kp[k] = static_cast<int8_t>((static_cast<uint8_t>(bytes[k / 4]) >> (2 * (k % 4)) & 3) - 1);
  return out;
}

// The SMPL-22 index (the first 22 of SMPL-X, the order of the released
// code's JOINT_NAMES) of each of the 17 joints, in joints.h order; -1: the
// eyes, which SMPL-22 lacks (the released code read zeros there).
constexpr std::array<int, kNumJoints> kSmpl22Index = {0, 1, 2, 4, 5, 10, 11, 12, 16, 17, 15, 18, 19, 20, 21, -1, -1};

// The clip as the fixture tool gave it to the released code: Z up by
// (x, y, z) -> (x, -z, y), every frame, eyes at 0.
std::vector<float> kp_joints_z_up(const kpe::NpyArray<float>& clip) {
  const int64_t frames = clip.shape[0];
  std::vector<float> out(static_cast<size_t>(frames) * kNumJoints * 3, 0.0f);
  for (int64_t i = 0; i < frames; ++i)
    for (int j = 0; j < kNumJoints; ++j) {
      if (kSmpl22Index[j] < 0) continue;
      const float* p = clip.data.data() + (i * 22 + kSmpl22Index[j]) * 3;
      float* q = out.data() + (i * kNumJoints + j) * 3;
      q[0] = p[0];
      q[1] = -p[2];
      q[2] = p[1];
    }
  return out;
}

bool reads_an_eye(const kpe::Phrase& p) {
  for (Joint j : {p.a, p.b})
    if (j == Joint::left_eye || j == Joint::right_eye) return true;
  return false;
}

TEST(OfficialFidelity, ClassesOfTheReleasedCodeOnRealClips) {
  const std::filesystem::path fixtures = std::filesystem::path(KPE_RELEASED_KP_FIXTURES);
  const auto clips = kpe_test::humanml3d_samples();
  if (clips.empty()) GTEST_SKIP() << "no humanml3d samples under " << kpe_test::shared_dir();
  const kpe::Catalog& catalog = kpe::Catalog::get(kpe::Profile::official);
  std::vector<uint8_t> available(kNumPhrases);
  int64_t compared_columns = 0;
  for (int c = 0; c < kNumPhrases; ++c) compared_columns += available[c] = !reads_an_eye(catalog[c]);
  EXPECT_EQ(compared_columns, kNumPhrases - 26) << "26 released columns read an eye (catalog-392.tsv)";
  int compared_clips = 0;
  for (const auto& clip_path : clips) {
    const std::filesystem::path fixture = fixtures / (clip_path.stem().string() + ".kp2");
    if (!std::filesystem::exists(fixture)) continue;
    SCOPED_TRACE(clip_path.string());
    const ReleasedClasses want = read_kp2(fixture);
    const auto clip = kpe::read_npy_file<float>(clip_path.string());
    ASSERT_EQ(clip.shape.size(), 3u);
    ASSERT_EQ(clip.shape[1], 22);
    ASSERT_EQ(clip.shape[0], want.frames) << "not the clip " << fixture << " was made from";
    kpe::MotionBatch batch;
    batch.append(clip_path.stem().string(), kp_joints_z_up(clip));
    const kpe_test::KpResult got =
        kpe_test::run_cpu(batch, kpe::Profile::official, kpe::default_threshold(kpe::Profile::official), available);
    int64_t differing = 0, nonzero = 0;
    for (int c = 0; c < kNumPhrases; ++c) {
      if (!available[c]) continue;
      int64_t column_differs = 0;
      for (int64_t f = 0; f < want.frames; ++f) {
        const int8_t expected = want.kp[f * kNumPhrases + c];
        nonzero += expected != 0;
        column_differs += got.cls(f, c) != expected;
      }
      differing += column_differs;
      if (column_differs) ADD_FAILURE() << catalog[c].id() << ": " << column_differs << " of " << want.frames << " frames differ";
    }
    EXPECT_EQ(differing, 0);
    // The comparison says something: a real body moves most columns.
    EXPECT_GT(nonzero, want.frames * compared_columns / 2);
    ++compared_clips;
  }
  EXPECT_EQ(compared_clips, 2) << "fixtures for 000000 and 012314 in " << fixtures;
}

}  // namespace
