// What a format reader makes of one source file: one motion or several (an
// MDM results file holds every sample), in metres and z up, at the source's
// own frame rate (extraction resamples).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/motion/conform.h"

namespace kpe {

struct ImportedMotion {
  std::string name;           // corpus name
  std::string skeleton;       // an engine skeleton name
  int num_joints = 0;         // J
  std::vector<float> joints;  // [T, J, 3], metres, z up
  double fps = 0;
  SourceFormat read_as;       // the rate, axes and units the source was read with
  std::vector<std::string> captions;  // the first is the corpus text
  // Decisions the reader took that the user should see (a BVH unit guessed
  // from the skeleton's height, ...): printed once each and stored.
  std::vector<std::string> notes;

  int64_t frames() const { return num_joints > 0 ? static_cast<int64_t>(joints.size()) / (3 * num_joints) : 0; }
};

// A motion from source-form joints [T, J, 3] in `format`'s axes and units:
// checks that `skeleton` takes J joints and that every coordinate is finite
// (InputError naming `source`, the frame and the joint), then converts to
// metres and z up (to_metres_z_up).
ImportedMotion imported_motion(std::string name, const std::string& skeleton, int num_joints,
                               std::vector<float> joints, const SourceFormat& format,
                               const std::string& source);

// Why `motion`, read from `source`, cannot be one person's motion (the
// plausibility checks of motion_plausibility.h, with the likely fix), as an
// error line naming `source` and, when the file holds several, the motion;
// nothing when it can be.
std::optional<std::string> implausible_motion(const ImportedMotion& motion, const std::string& source,
                                              bool one_of_several);

}  // namespace kpe
