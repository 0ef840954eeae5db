// Guessing a length unit from a person's size: the unit among m, cm, mm, in
// and the CMU unit (0.056444 m) that makes a height in file units the most
// plausible height of a person. Neither BVH files nor joint arrays say their
// unit: the BVH reader guesses it, the import's plausibility check names it.
#pragma once

#include <string_view>

namespace kpe {

struct UnitGuess {
  std::string_view unit;   // "m", "cm", "mm", "in" or "cmu"
  double metres_per_unit;
  double height_units;     // the height it was guessed from, in file units
};

// The unit whose metres give a height nearest to 1.48 m (the geometric
// middle of 1.0-2.2 m) on a log scale.
UnitGuess guess_units(double height_units);

}  // namespace kpe
