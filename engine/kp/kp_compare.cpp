#include "engine/kp/kp_compare.h"

#include <algorithm>
#include <cmath>

namespace kpe {

bool KpComparison::ok() const {
  return std::all_of(types.begin(), types.end(),
                     [](const TypeComparison& t) { return t.differing_outside == 0; });
}

void KpComparison::add(const KpComparison& other) {
  for (int t = 0; t < kNumPhraseTypes; ++t) {
    types[t].cells += other.types[t].cells;
    types[t].differing += other.types[t].differing;
    types[t].differing_outside += other.types[t].differing_outside;
    types[t].max_indicator_diff = std::max(types[t].max_indicator_diff, other.types[t].max_indicator_diff);
  }
}

KpComparison compare_kp(const Catalog& catalog, double threshold, int64_t frames,
                        const int8_t* reference_kp, const float* reference_indicators,
                        const int8_t* other_kp, const float* other_indicators, double margin) {
  KpComparison result;
  for (int64_t f = 0; f < frames; ++f) {
    for (int c = 0; c < catalog.size(); ++c) {
      TypeComparison& t = result.types[static_cast<int>(catalog[c].type)];
      const int64_t cell = f * catalog.size() + c;
      ++t.cells;
      const double ref = reference_indicators[cell];
      t.max_indicator_diff = std::max(t.max_indicator_diff, std::abs(ref - other_indicators[cell]));
      if (reference_kp[cell] == other_kp[cell]) continue;
      ++t.differing;
      if (std::abs(std::abs(ref) - threshold) > margin) ++t.differing_outside;
    }
  }
  return result;
}

}  // namespace kpe
