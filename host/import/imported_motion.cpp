#include "host/import/imported_motion.h"

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/motion/skeleton.h"
#include "host/hdf5/corpus_checks.h"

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
  return m;
}

}  // namespace kpe
