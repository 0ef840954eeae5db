// Joint positions to a BVH motion: the hierarchy of the skeleton's
// kinematic tree (export_hierarchy.h), offsets from each bone's mean length
// in its rest direction, the root's position and every node's rotation per
// frame (pose_solver.h) as Zrotation Xrotation Yrotation angles. The result
// is the struct kpe's BVH reader makes, so that bvh_writer.h writes it and
// engine/import/bvh_fk.h checks it.
#pragma once

#include <cstdint>

#include "engine/export/export_hierarchy.h"
#include "engine/import/bvh_parser.h"

namespace kpe {

// `joints` [frames, tree.size(), 3]: finite positions in the output's axes
// (`up`) and units, frames >= 1; fps > 0.
BvhMotion export_bvh(const KinematicTree& tree, const float* joints, int64_t frames, double fps, RestPose rest,
                     UpAxis up);

}  // namespace kpe
