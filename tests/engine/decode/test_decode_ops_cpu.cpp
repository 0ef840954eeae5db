// The decoder ops' CPU form against naive float64 evaluations written here,
// over odd shapes, for both instruction sets the process may choose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/base/error.h"
#include "engine/base/thread_pool.h"
#include "engine/decode/decode_ops.h"
#include "engine/decode/ops/cpu_kernels.h"
#include "engine/decode/ops/gelu.h"
#include "tests/engine/decode/decode_ops_test_data.h"

namespace {

using kpe::decode::Activation;
using kpe_test::expect_close;
using kpe_test::uniform;

std::vector<double> naive_linear(const std::vector<float>& x, int64_t rows, int64_t in, const std::vector<float>& w,
                                 const float* bias, int64_t out, Activation act, const float* residual) {
  std::vector<double> y(rows * out);
  for (int64_t m = 0; m < rows; ++m)
    for (int64_t n = 0; n < out; ++n) {
      double v = bias ? bias[n] : 0.0;
      for (int64_t k = 0; k < in; ++k) v += static_cast<double>(x[m * in + k]) * w[n * in + k];
      if (act == Activation::relu) v = std::max(v, 0.0);
      if (act == Activation::gelu) v = 0.5 * v * (1 + std::erf(v / std::sqrt(2.0)));
      y[m * out + n] = v + (residual ? residual[m * out + n] : 0.0);
    }
  return y;
}

std::vector<double> naive_attention(const std::vector<float>& qkv, const std::vector<int64_t>& offsets,
                                    int64_t width, int heads) {
  const int64_t hd = width / heads;
  std::vector<double> out(offsets.back() * width);
  for (size_t s = 0; s + 1 < offsets.size(); ++s)
    for (int h = 0; h < heads; ++h)
      for (int64_t i = offsets[s]; i < offsets[s + 1]; ++i) {
        std::vector<double> logits;
        for (int64_t j = offsets[s]; j < offsets[s + 1]; ++j) {
          double dot = 0;
          for (int64_t c = 0; c < hd; ++c)
            dot += static_cast<double>(qkv[i * 3 * width + h * hd + c]) * qkv[j * 3 * width + width + h * hd + c];
          logits.push_back(dot / std::sqrt(static_cast<double>(hd)));
        }
        const double top = *std::max_element(logits.begin(), logits.end());
        double sum = 0;
        for (double& l : logits) sum += l = std::exp(l - top);
        for (int64_t j = offsets[s]; j < offsets[s + 1]; ++j)
          for (int64_t c = 0; c < hd; ++c)
            out[i * width + h * hd + c] +=
                logits[j - offsets[s]] / sum * qkv[j * 3 * width + 2 * width + h * hd + c];
      }
  return out;
}

std::vector<double> naive_layer_norm(const std::vector<float>& x, int64_t rows, int64_t width,
                                     const std::vector<float>& gamma, const std::vector<float>& beta, double eps) {
  std::vector<double> y(x.size());
  for (int64_t m = 0; m < rows; ++m) {
    double mean = 0, var = 0;
    for (int64_t c = 0; c < width; ++c) mean += x[m * width + c];
    mean /= width;
    for (int64_t c = 0; c < width; ++c) var += (x[m * width + c] - mean) * (x[m * width + c] - mean);
    var /= width;
    for (int64_t c = 0; c < width; ++c)
      y[m * width + c] = (x[m * width + c] - mean) / std::sqrt(var + eps) * gamma[c] + beta[c];
  }
  return y;
}

// Both builds of the kernels, or only baseline where the CPU lacks AVX2+FMA.
std::vector<const kpe::decode::CpuKernels*> kernel_sets() {
  std::vector<const kpe::decode::CpuKernels*> sets{&kpe::decode::baseline::kernels};
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) sets.push_back(&kpe::decode::avx2::kernels);
#endif
  return sets;
}

constexpr double kTol = 1e-5;

TEST(DecodeOpsCpu, GeluErfApproximationIsWithinFloatOfStdErf) {
  double worst_erf = 0, worst_gelu = 0;
  for (int i = -800000; i <= 800000; ++i) {
    const float x = static_cast<float>(i) * 1e-5f;
    worst_erf = std::max(worst_erf, std::abs(kpe::decode::erf_as7126(x) - std::erf(static_cast<double>(x))));
    const double gelu = 0.5 * x * (1 + std::erf(x / std::sqrt(2.0)));
    worst_gelu = std::max(worst_gelu, std::abs(kpe::decode::gelu_erf(x) - gelu) / (1 + std::abs(gelu)));
  }
  // A&S 7.1.26 guarantees 1.5e-7; evaluated in float, 1 - poly * exp(-x^2)
  // cancels near 0 and adds a few ulp of 1 (where gelu scales it by x/2).
  EXPECT_LT(worst_erf, 6e-7);
  EXPECT_LT(worst_gelu, 1e-6);
  EXPECT_EQ(kpe::decode::gelu_erf(0.0f), 0.0f);
}

TEST(DecodeOpsCpu, LinearMatchesNaiveOverOddShapes) {
  kpe::ThreadPool pool(2);
  for (int64_t rows : {1, 7, 121, 1000})
    for (int64_t in : {32, 48, 256})
      for (int64_t out : {32, 48, 256, 263})
        for (Activation act : {Activation::none, Activation::relu, Activation::gelu}) {
          const uint32_t seed = static_cast<uint32_t>(rows * 7919 + in * 31 + out * 3 + static_cast<int>(act));
          const auto x = uniform(rows * in, -2, 2, seed), w = kpe_test::weights(out, in, seed + 1);
          const auto bias = uniform(out, -0.5f, 0.5f, seed + 2), residual = uniform(rows * out, -1, 1, seed + 3);
          const bool with_bias = seed % 3 != 0, with_residual = seed % 2 == 0;
          const auto expected = naive_linear(x, rows, in, w, with_bias ? bias.data() : nullptr, out, act,
                                             with_residual ? residual.data() : nullptr);
          std::vector<float> y(rows * out);
          kpe::decode::linear(x.data(), rows, in, w.data(), with_bias ? bias.data() : nullptr, out, act,
                              with_residual ? residual.data() : nullptr, y.data(), pool);
          const std::string what = "linear " + std::to_string(rows) + "x" + std::to_string(in) + "->" +
                                   std::to_string(out) + " act " + std::to_string(static_cast<int>(act));
          expect_close<float, double>(y, expected, kTol, what);
          for (const auto* k : kernel_sets()) {
            std::vector<float> yk(rows * out);
            k->linear_rows(x.data(), rows, in, w.data(), with_bias ? bias.data() : nullptr, out,
                           static_cast<int>(act), with_residual ? residual.data() : nullptr, yk.data());
            expect_close<float, double>(yk, expected, kTol, what + " " + k->isa);
          }
        }
}

TEST(DecodeOpsCpu, LinearResidualMayAliasOutput) {
  kpe::ThreadPool pool(2);
  const int64_t rows = 300, in = 48, out = 32;
  const auto x = uniform(rows * in, -1, 1, 5), w = kpe_test::weights(out, in, 6);
  auto y = uniform(rows * out, -1, 1, 7);
  const auto expected = naive_linear(x, rows, in, w, nullptr, out, Activation::gelu, y.data());
  kpe::decode::linear(x.data(), rows, in, w.data(), nullptr, out, Activation::gelu, y.data(), y.data(), pool);
  expect_close<float, double>(y, expected, kTol, "linear in place");
}

// linear_sequences: linear's values (against float64) over mixed lengths,
// one of them past a block, and each sequence's rows bit-identical when it
// is computed alone, with the residual aliasing the output.
TEST(DecodeOpsCpu, LinearSequencesMatchesNaiveAndEachSequenceAlone) {
  kpe::ThreadPool pool(2);
  const std::vector<int64_t> lengths = kpe_test::mixed_lengths();
  const std::vector<int64_t> offsets = kpe_test::packed_offsets(lengths);
  const int64_t rows = offsets.back(), in = 48, out = 263;
  const auto x = uniform(rows * in, -2, 2, 11), w = kpe_test::weights(out, in, 12);
  const auto bias = uniform(out, -0.5f, 0.5f, 13);
  auto y = uniform(rows * out, -1, 1, 14);
  const std::vector<float> residual = y;
  const auto expected = naive_linear(x, rows, in, w, bias.data(), out, Activation::gelu, residual.data());
  kpe::decode::linear_sequences(x.data(), offsets, in, w.data(), bias.data(), out, Activation::gelu, y.data(),
                                y.data(), pool);
  expect_close<float, double>(y, expected, kTol, "linear_sequences");
  for (size_t s = 0; s < lengths.size(); ++s) {
    const int64_t first = offsets[s], n = lengths[s];
    std::vector<float> alone(residual.begin() + first * out, residual.begin() + (first + n) * out);
    const std::vector<int64_t> one{0, n};
    kpe::decode::linear_sequences(x.data() + first * in, one, in, w.data(), bias.data(), out, Activation::gelu,
                                  alone.data(), alone.data(), pool);
    EXPECT_TRUE(std::equal(alone.begin(), alone.end(), y.begin() + first * out)) << "sequence " << s;
  }
}

TEST(DecodeOpsCpu, SelfAttentionMatchesNaiveOverMixedLengthsAndHeads) {
  kpe::ThreadPool pool(2);
  for (int64_t width : {32, 48, 256})
    for (int heads : {1, 3, 4, 8}) {
      if (width % heads) continue;
      const auto lengths = kpe_test::mixed_lengths();
      const auto offsets = kpe_test::packed_offsets(lengths);
      const auto qkv = uniform(offsets.back() * 3 * width, -1.5f, 1.5f, static_cast<uint32_t>(width * 10 + heads));
      std::vector<float> out(offsets.back() * width);
      kpe::decode::self_attention(qkv.data(), offsets, width, heads, out.data(), pool);
      const auto expected = naive_attention(qkv, offsets, width, heads);
      const std::string what = "attention width " + std::to_string(width) + " heads " + std::to_string(heads);
      expect_close<float, double>(out, expected, kTol, what);
      for (const auto* k : kernel_sets()) {
        std::vector<float> ok(out.size());
        for (size_t s = 0; s + 1 < offsets.size(); ++s)
          for (int h = 0; h < heads; ++h)
            k->attention_head(qkv.data() + offsets[s] * 3 * width, offsets[s + 1] - offsets[s], width,
                              width / heads, h, ok.data() + offsets[s] * width);
        expect_close<float, double>(ok, expected, kTol, what + " " + k->isa);
      }
    }
}

TEST(DecodeOpsCpu, SelfAttentionIsStableForLargeLogitsAndSingleFrames) {
  kpe::ThreadPool pool(2);
  const int64_t width = 32;
  const std::vector<int64_t> lengths{1, 1, 1, 340, 1};
  const auto offsets = kpe_test::packed_offsets(lengths);
  // Logits of several hundred (exp overflows float without the max shift),
  // exact in float so that the comparison measures the softmax alone: q and
  // k are integers, the scale 1/sqrt(16) a power of 2.
  auto qkv = uniform(offsets.back() * 3 * width, -1, 1, 77);
  for (int64_t m = 0; m < offsets.back(); ++m)
    for (int64_t c = 0; c < 2 * width; ++c) qkv[m * 3 * width + c] = std::round(qkv[m * 3 * width + c] * 12);
  std::vector<float> out(offsets.back() * width);
  kpe::decode::self_attention(qkv.data(), offsets, width, 2, out.data(), pool);
  for (float v : out) ASSERT_TRUE(std::isfinite(v));
  expect_close<float, double>(out, naive_attention(qkv, offsets, width, 2), kTol, "attention large logits");
  // A sequence of one frame attends only to itself: its output is its v.
  for (int64_t c = 0; c < width; ++c) EXPECT_EQ(out[c], qkv[2 * width + c]);
}

TEST(DecodeOpsCpu, SelfAttentionRejectsWidthNotAMultipleOfHeads) {
  kpe::ThreadPool pool(1);
  std::vector<float> qkv(3 * 32), out(32);
  const std::vector<int64_t> offsets{0, 1};
  EXPECT_THROW(kpe::decode::self_attention(qkv.data(), offsets, 32, 3, out.data(), pool), kpe::Error);
  const std::vector<int64_t> decreasing{0, 1, 0};
  EXPECT_THROW(kpe::decode::self_attention(qkv.data(), decreasing, 32, 1, out.data(), pool), kpe::Error);
}

TEST(DecodeOpsCpu, LayerNormMatchesNaiveWithLargeMeans) {
  kpe::ThreadPool pool(2);
  for (int64_t rows : {1, 7, 121, 1000})
    for (int64_t width : {32, 48, 256, 263}) {
      const uint32_t seed = static_cast<uint32_t>(rows * 13 + width);
      // A mean of 100 against a spread of 1: a one-pass variance would lose it.
      auto x = uniform(rows * width, 99, 101, seed);
      const auto gamma = uniform(width, 0.5f, 1.5f, seed + 1), beta = uniform(width, -0.5f, 0.5f, seed + 2);
      const auto expected = naive_layer_norm(x, rows, width, gamma, beta, 1e-5);
      std::vector<float> y(x.size());
      kpe::decode::layer_norm(x.data(), rows, width, gamma.data(), beta.data(), 1e-5f, y.data(), pool);
      const std::string what = "layer_norm " + std::to_string(rows) + "x" + std::to_string(width);
      expect_close<float, double>(y, expected, 1e-5, what);
      kpe::decode::layer_norm(x.data(), rows, width, gamma.data(), beta.data(), 1e-5f, x.data(), pool);
      expect_close<float, float>(x, y, 0, what + " in place");
    }
}

TEST(DecodeOpsCpu, AddSequenceRowsAddsEachSequencesRowToItsFrames) {
  const std::vector<int64_t> lengths{2, 0, 1, 3};
  const auto offsets = kpe_test::packed_offsets(lengths);
  const int64_t width = 3;
  const auto x = uniform(6 * width, -1, 1, 9), rows = uniform(4 * width, -1, 1, 10);
  std::vector<float> y(x.size());
  kpe::decode::add_sequence_rows(x.data(), offsets, width, rows.data(), y.data());
  const int sequence_of_frame[6] = {0, 0, 2, 3, 3, 3};
  for (int m = 0; m < 6; ++m)
    for (int c = 0; c < width; ++c)
      EXPECT_EQ(y[m * width + c], x[m * width + c] + rows[sequence_of_frame[m] * width + c]);
}


std::vector<double> naive_cross_attention(const std::vector<float>& q, const std::vector<int64_t>& offsets,
                                          const std::vector<float>& kv, int64_t memory, int64_t width, int heads) {
  const int64_t hd = width / heads;
  std::vector<double> out(offsets.back() * width);
  for (size_t s = 0; s + 1 < offsets.size(); ++s)
    for (int64_t i = offsets[s]; i < offsets[s + 1]; ++i)
      for (int h = 0; h < heads; ++h) {
        std::vector<double> logits;
        for (int64_t j = 0; j < memory; ++j) {
          double dot = 0;
          for (int64_t c = 0; c < hd; ++c)
            dot += static_cast<double>(q[i * width + h * hd + c]) * kv[(s * memory + j) * 2 * width + h * hd + c];
          logits.push_back(dot / std::sqrt(static_cast<double>(hd)));
        }
        const double top = *std::max_element(logits.begin(), logits.end());
        double sum = 0;
        for (double& l : logits) sum += l = std::exp(l - top);
        for (int64_t j = 0; j < memory; ++j)
          for (int64_t c = 0; c < hd; ++c)
            out[i * width + h * hd + c] += logits[j] / sum * kv[(s * memory + j) * 2 * width + width + h * hd + c];
      }
  return out;
}

TEST(DecodeOpsCpu, CrossAttentionMatchesNaiveOverMemorySizesAndHeads) {
  kpe::ThreadPool pool(2);
  for (int64_t memory : {1, 2, 3, 7})
    for (int64_t width : {32, 48})
      for (int heads : {1, 4, 3}) {
        if (width % heads) continue;
        const auto lengths = kpe_test::mixed_lengths();
        const auto offsets = kpe_test::packed_offsets(lengths);
        const int64_t sequences = static_cast<int64_t>(lengths.size());
        const auto q = uniform(offsets.back() * width, -2, 2, static_cast<uint32_t>(memory * 100 + width + heads));
        const auto kv = uniform(sequences * memory * 2 * width, -2, 2, static_cast<uint32_t>(memory + width * heads));
        std::vector<float> out(offsets.back() * width);
        kpe::decode::cross_attention(q.data(), offsets, kv.data(), memory, width, heads, out.data(), pool);
        expect_close<float, double>(out, naive_cross_attention(q, offsets, kv, memory, width, heads), kTol,
                                    "cross attention memory " + std::to_string(memory) + " width " +
                                        std::to_string(width) + " heads " + std::to_string(heads));
      }
}

TEST(DecodeOpsCpu, CrossAttentionToOneTokenIsItsValueAndLargeLogitsStayFinite) {
  kpe::ThreadPool pool(2);
  const int64_t width = 16;
  const std::vector<int64_t> offsets{0, 3, 4};
  auto q = uniform(4 * width, -1, 1, 5);
  for (float& v : q) v *= 400;  // logits of thousands: exp overflows float without the max shift
  const auto kv = uniform(2 * 2 * width, -1, 1, 6);
  std::vector<float> out(4 * width);
  kpe::decode::cross_attention(q.data(), offsets, kv.data(), 1, width, 2, out.data(), pool);
  for (int64_t r = 0; r < 4; ++r)
    for (int64_t c = 0; c < width; ++c) EXPECT_EQ(out[r * width + c], kv[(r < 3 ? 0 : 1) * 2 * width + width + c]);
  const auto kv2 = uniform(2 * 2 * 2 * width, -1, 1, 7);
  kpe::decode::cross_attention(q.data(), offsets, kv2.data(), 2, width, 2, out.data(), pool);
  for (float v : out) ASSERT_TRUE(std::isfinite(v));
  EXPECT_THROW(kpe::decode::cross_attention(q.data(), offsets, kv.data(), 0, width, 2, out.data(), pool), kpe::Error);
}

}  // namespace
