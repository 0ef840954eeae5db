// Sizes in messages and descriptions, one spelling everywhere.
#pragma once

#include <cstdint>
#include <string>

namespace kpe {

// "17 bytes", "4 KiB", "300 MiB", and the exact count where rounding would
// hide it: "4.0 KiB (4097 bytes)".
std::string format_bytes(uint64_t bytes);

}  // namespace kpe
