// NumPy .npy bytes (format version 1.0) of a little-endian float32 array in
// C order, as np.save writes one: what T2M-GPT and MoMask save their joints
// as, and what engine/io/npy.h reads back.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace kpe {

// The magic, version 1.0 and the header dictionary of an array of dtype
// `descr` ("<f4", "|O") and `shape`, padded with spaces to a multiple of 64
// bytes (NumPy's alignment): what precedes the values.
std::string npy_header_bytes(std::string_view descr, std::span<const int64_t> shape);

// The file's bytes: the magic, the header dictionary padded with spaces to
// a multiple of 64 bytes (NumPy's alignment), then the values.
std::string npy_float32_bytes(std::span<const int64_t> shape, std::span<const float> values);

}  // namespace kpe
