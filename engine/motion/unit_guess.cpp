#include "engine/motion/unit_guess.h"

#include <cmath>

namespace kpe {

UnitGuess guess_units(double height_units) {
  static constexpr UnitGuess kUnits[] = {
      {"m", 1.0, 0.0}, {"cm", 0.01, 0.0}, {"mm", 0.001, 0.0}, {"in", 0.0254, 0.0}, {"cmu", 0.056444, 0.0}};
  const double middle = std::sqrt(1.0 * 2.2);
  UnitGuess best = kUnits[0];
  for (const UnitGuess& u : kUnits)
    if (std::fabs(std::log(height_units * u.metres_per_unit / middle)) <
        std::fabs(std::log(height_units * best.metres_per_unit / middle)))
      best = u;
  best.height_units = height_units;
  return best;
}

}  // namespace kpe
