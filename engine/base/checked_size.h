// Sizes computed from counts that a file declares (frames x channels, a
// shape's extents x the element size, counts x strides): a product that
// does not fit is refused by the caller, naming the file and the item,
// instead of wrapping round to a small allocation that the data then
// overruns.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>

namespace kpe {

// The product of `factors`, or nullopt when it exceeds `limit`.
inline std::optional<uint64_t> checked_product(std::span<const uint64_t> factors,
                                               uint64_t limit = std::numeric_limits<uint64_t>::max()) {
  uint64_t product = 1;
  for (const uint64_t f : factors)
    if (__builtin_mul_overflow(product, f, &product) || product > limit) return std::nullopt;
  return product;
}
inline std::optional<uint64_t> checked_product(std::initializer_list<uint64_t> factors,
                                               uint64_t limit = std::numeric_limits<uint64_t>::max()) {
  return checked_product(std::span<const uint64_t>(factors.begin(), factors.size()), limit);
}

// `value` as an int, or nullopt when it is negative or beyond INT_MAX
// (joint, vertex and column counts are ints in memory).
inline std::optional<int> checked_int(int64_t value) {
  if (value < 0 || value > std::numeric_limits<int>::max()) return std::nullopt;
  return static_cast<int>(value);
}

}  // namespace kpe
