// Inputs of the decoder-op tests (the CPU form here, the Vulkan kernels in
// tests/host/decode/) and the one closeness rule they share: seeded uniform
// values, packed-sequence offsets, |a - e| <= tol (1 + |e|).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace kpe_test {

inline std::vector<float> uniform(size_t n, float lo, float hi, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(lo, hi);
  std::vector<float> v(n);
  for (float& x : v) x = d(rng);
  return v;
}

// A weight matrix [out, in] on PyTorch's initialisation scale, 1/sqrt(in).
inline std::vector<float> weights(int64_t out, int64_t in, uint32_t seed) {
  const float bound = 1.0f / std::sqrt(static_cast<float>(in));
  return uniform(static_cast<size_t>(out * in), -bound, bound, seed);
}

inline std::vector<int64_t> packed_offsets(std::span<const int64_t> lengths) {
  std::vector<int64_t> offsets{0};
  for (int64_t l : lengths) offsets.push_back(offsets.back() + l);
  return offsets;
}

// Lengths 1..300 mixed in one batch, the long one in the middle.
inline std::vector<int64_t> mixed_lengths() { return {1, 7, 300, 45, 1, 121, 2, 64, 13}; }

template <typename Actual, typename Expected>
void expect_close(std::span<const Actual> actual, std::span<const Expected> expected, double tol,
                  const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  size_t bad = 0;
  for (size_t i = 0; i < actual.size(); ++i) {
    const double a = actual[i], e = expected[i];
    if (!(std::abs(a - e) <= tol * (1 + std::abs(e))) && bad++ < 5)
      ADD_FAILURE() << what << ": element " << i << " is " << a << ", expected " << e;
  }
  EXPECT_EQ(bad, 0u) << what << ": elements out of tolerance " << tol;
}

}  // namespace kpe_test
