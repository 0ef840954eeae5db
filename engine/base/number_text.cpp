#include "engine/base/number_text.h"

#include <cmath>
#include <cstdio>

namespace kpe {

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::string count_text(double value) {
  if (!(std::fabs(value) < 1e15)) return number_text(value);
  char text[32];
  std::snprintf(text, sizeof text, "%.0f", value);
  return text;
}

}  // namespace kpe
