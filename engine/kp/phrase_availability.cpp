#include "engine/kp/phrase_availability.h"

#include <algorithm>

namespace kpe {

std::vector<uint8_t> phrase_availability(const Skeleton& skeleton, const Catalog& catalog) {
  std::vector<uint8_t> available(catalog.size());
  for (int c = 0; c < catalog.size(); ++c) {
    const auto joints = catalog[c].joints();
    available[c] = std::all_of(joints.begin(), joints.end(),
                               [&](Joint j) { return skeleton.has(j); });
  }
  return available;
}

}  // namespace kpe
