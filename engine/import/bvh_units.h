// The size of a BVH skeleton, that its length unit is guessed from
// (guess_units): BVH files do not say their unit.
#pragma once

#include "engine/import/bvh_parser.h"
#include "engine/import/joint_map.h"
#include "engine/motion/unit_guess.h"

namespace kpe {

// The skeleton's standing height in file units: the bone lengths from the
// head (its End Site when it has one) down the hierarchy and back up to each
// foot joint, the mean of both feet. Bone lengths rather than the rest
// pose's vertical extent, because rest poses need not be upright (the
// Bandai-Namco bones lie along x at rest).
double bvh_standing_height(const BvhMotion& motion, const KpSelection& selection);

}  // namespace kpe
