// The frames `kpe interpolate --mask-ratio R --seed S` masks: in every
// sequence round(R * T) of its T frames (at most T - 1: one frame stays
// known), drawn without replacement by a partial Fisher-Yates shuffle on
// std::mt19937_64 seeded with S, sequence after sequence, so that a seed
// gives the same frames on every platform.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace kpe::joint {

// masked [offsets.back()]: 1 for a masked frame. Throws kpe::Error unless
// 0 <= ratio < 1.
std::vector<uint8_t> random_frame_mask(std::span<const int64_t> offsets, double ratio, uint64_t seed);

}  // namespace kpe::joint
