#include "host/hdf5/scaleoffset_int8.h"

#include <algorithm>
#include <bit>
#include <cstring>

namespace kpe {
namespace {

static_assert(std::endian::native == std::endian::little, "pack_2bit reads code words little endian");

constexpr unsigned kFullPrecision = 8;
// Values are coded and packed a block at a time, so the codes stay in L1.
constexpr size_t kBlock = 4096;

struct ValueRange {
  int min = 0;
  int max = 0;
};

// Smallest and largest value other than the fill value; 0 and 0 when every
// value is the fill value (HDF5 starts from zero too). Branch-free so that
// it vectorises with SSE2, which has min/max for unsigned bytes only:
// v ^ 0x80 orders signed bytes as unsigned ones, and the fill value is
// masked to the neutral element of each.
ValueRange non_fill_range(std::span<const int8_t> values, int8_t fill) {
  uint8_t lo = 0xFF, hi = 0;
  for (const int8_t v : values) {
    const auto biased = static_cast<uint8_t>(static_cast<uint8_t>(v) ^ 0x80);
    const auto fill_mask = static_cast<uint8_t>(-static_cast<int>(v == fill));
    const auto low = static_cast<uint8_t>(biased | fill_mask);
    const auto high = static_cast<uint8_t>(biased & ~fill_mask);
    lo = low < lo ? low : lo;
    hi = high > hi ? high : hi;
  }
  if (lo > hi) return {};
  return {int{lo} - 128, int{hi} - 128};
}

unsigned ceil_log2(unsigned n) {
  unsigned bits = 0;
  while ((1u << bits) < n) ++bits;
  return bits;
}

unsigned minbits_for(ValueRange range) {
  const unsigned spread = static_cast<unsigned>(range.max - range.min);
  if (spread > 253) return kFullPrecision;  // HDF5: no code left for the fill value
  return std::min(ceil_log2(spread + 2), kFullPrecision);
}

// `out` is zeroed already: bytes 13..20 stay zero.
void write_header(uint8_t* out, unsigned minbits, int64_t minval) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<uint8_t>(minbits >> (8 * i));
  out[4] = sizeof(uint64_t);
  const auto bits = static_cast<uint64_t>(minval);
  for (int i = 0; i < 8; ++i) out[5 + i] = static_cast<uint8_t>(bits >> (8 * i));
}

struct Coding {
  int8_t fill;
  int8_t min;
  uint8_t fill_code;  // all ones: (1 << minbits) - 1
  unsigned minbits;
};

void code_block(const int8_t* values, size_t n, const Coding& c, uint8_t* codes) {
  for (size_t i = 0; i < n; ++i)
    codes[i] = values[i] == c.fill ? c.fill_code : static_cast<uint8_t>(values[i] - c.min);
}

// The common KP case, 2 bits: four codes per output byte, the first in the
// top bits. Whole words of four codes in a loop the compiler vectorises.
size_t pack_2bit(const uint8_t* codes, size_t n, uint8_t* out) {
  const size_t words = n / 4;
  for (size_t i = 0; i < words; ++i) {
    uint32_t w;
    std::memcpy(&w, codes + 4 * i, sizeof w);
    out[i] = static_cast<uint8_t>(((w << 6) & 0xC0) | ((w >> 4) & 0x30) | ((w >> 14) & 0x0C) |
                                  ((w >> 24) & 0x03));
  }
  for (size_t k = 0; k < n % 4; ++k)
    out[words] |= static_cast<uint8_t>(codes[4 * words + k] << (6 - 2 * k));
  return words;
}

// Any other width, most significant bit first, across blocks.
class BitPacker {
 public:
  BitPacker(unsigned bits, uint8_t* out) : bits_(bits), out_(out) {}
  void put(const uint8_t* codes, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      pending_ = (pending_ << bits_) | codes[i];
      pending_bits_ += bits_;
      if (pending_bits_ >= 8) {
        pending_bits_ -= 8;
        *out_++ = static_cast<uint8_t>(pending_ >> pending_bits_);
        pending_ &= (1u << pending_bits_) - 1;
      }
    }
  }
  void finish() {
    if (pending_bits_ > 0) *out_ = static_cast<uint8_t>(pending_ << (8 - pending_bits_));
  }

 private:
  unsigned bits_;
  uint8_t* out_;
  uint32_t pending_ = 0;  // the low pending_bits_ bits are not stored yet
  unsigned pending_bits_ = 0;
};

void pack_codes(std::span<const int8_t> values, const Coding& c, uint8_t* out) {
  uint8_t codes[kBlock];
  BitPacker packer(c.minbits, out);
  for (size_t start = 0; start < values.size(); start += kBlock) {
    const size_t n = std::min(kBlock, values.size() - start);
    code_block(values.data() + start, n, c, codes);
    if (c.minbits == 2)
      out += pack_2bit(codes, n, out);  // blocks are whole words but the last
    else
      packer.put(codes, n);
  }
  if (c.minbits != 2) packer.finish();
}

}  // namespace

std::vector<uint8_t> encode_scaleoffset_int8(std::span<const int8_t> values, int8_t fill_value) {
  const ValueRange range = non_fill_range(values, fill_value);
  const unsigned minbits = minbits_for(range);
  if (minbits == kFullPrecision) {
    std::vector<uint8_t> out(kScaleOffsetHeaderBytes + values.size());
    write_header(out.data(), minbits, 0);
    std::memcpy(out.data() + kScaleOffsetHeaderBytes, values.data(), values.size());
    return out;
  }
  std::vector<uint8_t> out(kScaleOffsetHeaderBytes + values.size() * minbits / 8 + 1, 0);
  write_header(out.data(), minbits, range.min);
  const Coding coding{fill_value, static_cast<int8_t>(range.min),
                      static_cast<uint8_t>((1u << minbits) - 1), minbits};
  pack_codes(values, coding, out.data() + kScaleOffsetHeaderBytes);
  return out;
}

}  // namespace kpe
