#include "engine/import/imported_motion.h"

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/motion/corpus_checks.h"
#include "engine/motion/motion_plausibility.h"
#include "engine/motion/skeleton.h"

namespace kpe {

ImportedMotion imported_motion(std::string name, const std::string& skeleton, int num_joints,
                               std::vector<float> joints, const SourceFormat& format,
                               const std::string& source) {
  if (!skeleton_by_name(skeleton).accepts(num_joints))
    throw InputError(source + ": skeleton " + shown_text(skeleton) + " does not take " + std::to_string(num_joints) +
                     " joints per frame");
  const size_t bad = first_bad_coordinate(joints, format.metres_per_unit);
  if (bad != joints.size())
    throw InputError(source + ": frame " + std::to_string(bad / (3 * num_joints)) + " joint " +
                     std::to_string(bad / 3 % num_joints) + ": " +
                     bad_coordinate_problem(joints[bad], format.metres_per_unit));
  to_metres_z_up(joints, format);
  ImportedMotion m;
  m.name = std::move(name);
  m.skeleton = skeleton;
  m.num_joints = num_joints;
  m.joints = std::move(joints);
  m.fps = format.fps;
  m.read_as = format;
  return m;
}

std::optional<std::string> implausible_motion(const ImportedMotion& motion, const std::string& source,
                                              bool one_of_several) {
  const BodyMeasures measures = measure_body(skeleton_by_name(motion.skeleton), motion.joints.data(),
                                             motion.frames(), motion.num_joints, motion.fps);
  const std::optional<std::string> problem = implausibility(measures, motion.read_as);
  if (!problem) return std::nullopt;
  return source + ": " + (one_of_several ? "motion " + shown_text(motion.name) + ": " : "") + *problem;
}

}  // namespace kpe
