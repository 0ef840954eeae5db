// The plausibility checks on the real recordings of ../shared/motion-samples
// (Bandai-Namco and CMU BVH, HumanML3D joints), read as `kpe import` reads
// them: every clip is a body, with the margins the limits were chosen from
// (printed), and every clip read with the other up axis is refused naming
// --up-axis.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/motion/motion_plausibility.h"
#include "engine/import/source_readers.h"
#include "tests/support/engine_test_support.h"

namespace kpe {
namespace {

namespace fs = std::filesystem;

// The extremes over the clips of what the checks read.
struct Margins {
  int clips = 0;
  double least_upright = 1, least_height = 1e9, most_height = 0, top_speed = 0, most_fast_seconds = 0;
  double most_upright_read_wrongly = 0;
  std::string least_upright_clip, fastest_clip;
};

std::vector<ImportedMotion> read_all(const std::vector<std::string>& sources, const ImportOptions& options) {
  const SourceReader reader(options);
  std::vector<ImportedMotion> motions;
  for (const SourceFile& file : list_source_files(sources, source_extensions(options.format)))
    for (ImportedMotion& m : reader.read(file)) motions.push_back(std::move(m));
  return motions;
}

BodyMeasures measures_of(const ImportedMotion& m) {
  return measure_body(skeleton_by_name(m.skeleton), m.joints.data(), m.frames(), m.num_joints, m.fps);
}

TEST(ImportPlausibility, EveryRealClipIsABodyAndNotWithTheOtherUpAxis) {
  const fs::path samples = kpe_test::shared_dir() / "motion-samples";
  if (!fs::exists(samples / "bvh" / "bandai-namco")) GTEST_SKIP() << "no " << samples;
  const std::vector<std::string> sources = {(samples / "bvh" / "bandai-namco").string(),
                                            (samples / "bvh" / "cmu").string(), (samples / "humanml3d").string()};
  Margins m;
  for (const ImportedMotion& motion : read_all(sources, ImportOptions{})) {
    const BodyMeasures b = measures_of(motion);
    EXPECT_EQ(implausibility(b, motion.read_as), std::nullopt) << motion.name;
    ++m.clips;
    if (b.upright_share() < m.least_upright) m.least_upright = b.upright_share(), m.least_upright_clip = motion.name;
    m.least_height = std::min(m.least_height, b.standing_height);
    m.most_height = std::max(m.most_height, b.standing_height);
    if (b.top_speed > m.top_speed) m.top_speed = b.top_speed, m.fastest_clip = motion.name;
    m.most_fast_seconds = std::max(m.most_fast_seconds, b.fast_seconds);
  }
  EXPECT_EQ(m.clips, 179);
  // Every source here is y up: read as z up, the trunk lies along +y.
  ImportOptions wrong;
  wrong.up_axis = UpAxis::z;
  for (const ImportedMotion& motion : read_all(sources, wrong)) {
    const BodyMeasures b = measures_of(motion);
    m.most_upright_read_wrongly = std::max(m.most_upright_read_wrongly, b.upright_share());
    const std::string problem = implausibility(b, motion.read_as).value_or("");
    EXPECT_NE(problem.find("try --up-axis y"), std::string::npos) << motion.name << ": " << problem;
  }
  std::printf("%d clips: upright in %.1f%% of frames at least (%s; %.1f%% at most with the other up axis), "
              "standing heights %.3f to %.3f m, joints up to %.1f m/s (%s), above %.0f m/s for %.3f s at most\n",
              m.clips, 100 * m.least_upright, m.least_upright_clip.c_str(), 100 * m.most_upright_read_wrongly,
              m.least_height, m.most_height, m.top_speed, m.fastest_clip.c_str(), kMaxJointSpeed,
              m.most_fast_seconds);
  // The margins the limits were chosen with.
  EXPECT_GT(m.least_upright, 0.6);
  EXPECT_LT(m.most_upright_read_wrongly, 0.4);
  EXPECT_GT(m.least_height, 2 * kMinStandingHeight);
  EXPECT_LT(m.most_height, kMaxStandingHeight / 1.5);
  EXPECT_LT(m.most_fast_seconds, kMaxFastSeconds / 2);
}

}  // namespace
}  // namespace kpe
