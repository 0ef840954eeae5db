// HDF5's scale-offset filter (H5Z_FILTER_SCALEOFFSET, built into every
// HDF5) re-implemented for int8 chunks, so KP chunks can be encoded on our
// own threads and stored with H5Dwrite_chunk while any HDF5 reader (h5py
// included) decodes them with the stock filter.
//
// The chunk format, as H5Zscaleoffset.c writes it for a signed char dataset
// with H5Z_SO_INT and H5Z_SO_INT_MINBITS_DEFAULT (minbits chosen per chunk)
// and a defined fill value:
//   bytes 0..3   minbits, little endian
//   byte  4      8 (the size of minval)
//   bytes 5..12  minval, little endian, sign-extended to 64 bits
//   bytes 13..20 zero
//   then every value's `minbits`-bit code, packed most significant bit
//   first, zero padded, followed by one more zero byte (HDF5 always
//   allocates and stores count * minbits / 8 + 1 bytes).
// The code of a value is value - minval, except that the fill value is
// coded as all ones; minval is the smallest value other than the fill
// value (0 when there is none) and minbits = ceil(log2(max - min + 2)).
// With minbits of 8 the chunk holds the 21-byte header and the raw values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace kpe {

inline constexpr size_t kScaleOffsetHeaderBytes = 21;

// Encodes one whole chunk (edge-chunk padding included) of int8 values for a
// dataset whose fill value is `fill_value`. Byte-identical to HDF5's own
// filter output except where HDF5 would store values it cannot decode: for
// chunks whose non-fill values span 127..253, HDF5 1.10 picks minbits 8 yet
// stores the offset codes, so they read back wrong; this encoder stores
// those chunks raw (minbits 8), which HDF5 reads back correctly.
std::vector<uint8_t> encode_scaleoffset_int8(std::span<const int8_t> values, int8_t fill_value);

}  // namespace kpe
