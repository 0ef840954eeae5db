// Checks of the packed-sequence layout that every op over offsets shares.
#pragma once

#include <cstdint>
#include <span>

namespace kpe::decode {

// offsets[0] == 0 and non-decreasing, or a kpe::Error naming `op`: the
// number of sequences is offsets.size() - 1, rows offsets.back().
void check_offsets(const char* op, std::span<const int64_t> offsets);

}  // namespace kpe::decode
