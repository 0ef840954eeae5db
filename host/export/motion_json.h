// One sequence as JSON for web tools (three.js and the like), one object:
//   {"name": "dataset-1/walk", "skeleton": "humanml3d", "fps": 20,
//    "units": "m", "up_axis": "y",
//    "joints": ["pelvis", ...], "parents": [-1, 0, ...],
//    "frames": [[[x, y, z], ...J], ...T]}
// Numbers in the shortest form that reads back as the same float32.
#pragma once

#include <string>

#include "engine/motion/kinematic_tree.h"

namespace kpe {

struct MotionJsonHeader {
  std::string name, units, up_axis;
  double fps = 0;
};

// `joints` [frames, tree.size(), 3] in the header's units and axes.
std::string motion_json(const MotionJsonHeader& header, const KinematicTree& tree, const float* joints,
                        int64_t frames);

}  // namespace kpe
