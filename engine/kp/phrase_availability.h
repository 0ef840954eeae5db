// Which phrases a skeleton can have: a phrase reads joints, and a KP joint
// the skeleton lacks (eyes in smpl, smplh and humanml3d) makes every phrase
// that reads it unavailable, never invented.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/kp/catalog.h"
#include "engine/motion/skeleton.h"

namespace kpe {

// 1 where every joint the phrase reads exists in the skeleton.
std::vector<uint8_t> phrase_availability(const Skeleton& skeleton, const Catalog& catalog);

}  // namespace kpe
