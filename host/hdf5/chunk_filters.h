// The byte transform of HDF5's built-in deflate filter, run on our own
// threads so that chunks reach H5Dwrite_chunk already filtered (HDF5 would
// run its filters on the one thread that holds the lock).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace kpe {

// A zlib stream of `data` at `level`: what H5Z_FILTER_DEFLATE stores (it
// calls zlib's compress2) and what it inflates on reading.
std::vector<uint8_t> zlib_compress(std::span<const uint8_t> data, int level);

}  // namespace kpe
