// Comparing two extractions of the same frames (the CPU reference against a
// device path), per phrase type. A class may differ only where the reference
// indicator lies within `margin` of the threshold: there float32 rounding
// may legitimately land on either side.
#pragma once

#include <array>
#include <cstdint>

#include "engine/kp/catalog.h"

namespace kpe {

struct TypeComparison {
  int64_t cells = 0;
  int64_t differing = 0;           // cells whose class differs
  int64_t differing_outside = 0;   // ... with the reference farther than margin from the threshold
  double max_indicator_diff = 0;
};

struct KpComparison {
  std::array<TypeComparison, kNumPhraseTypes> types{};
  bool ok() const;  // no class differs outside the margin
  void add(const KpComparison& other);
};

inline constexpr double kClassMargin = 1e-6;

// reference_* and other_* are [frames, 392]; indicators are required.
KpComparison compare_kp(const Catalog& catalog, double threshold, int64_t frames,
                        const int8_t* reference_kp, const float* reference_indicators,
                        const int8_t* other_kp, const float* other_indicators,
                        double margin = kClassMargin);

}  // namespace kpe
