// Guessing the length unit of a BVH skeleton from its size: the unit among
// m, cm, mm, in and the CMU unit (0.056444 m) that makes the person's height
// most plausible. BVH files do not say their unit.
#pragma once

#include <string_view>

#include "engine/import/bvh_parser.h"
#include "engine/import/joint_map.h"

namespace kpe {

struct UnitGuess {
  std::string_view unit;   // "m", "cm", "mm", "in" or "cmu"
  double metres_per_unit;
  double height_units;     // the height it was guessed from, in file units
};

// The skeleton's standing height in file units: the bone lengths from the
// head (its End Site when it has one) down the hierarchy and back up to each
// foot joint, the mean of both feet. Bone lengths rather than the rest
// pose's vertical extent, because rest poses need not be upright (the
// Bandai-Namco bones lie along x at rest).
double bvh_standing_height(const BvhMotion& motion, const KpSelection& selection);

// The unit whose metres give a height nearest to 1.48 m (the geometric
// middle of 1.0-2.2 m) on a log scale.
UnitGuess guess_units(double height_units);

}  // namespace kpe
