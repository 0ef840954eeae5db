// The bodies of CpuKernels, compiled once per instruction set by
// cpu_kernels_<isa>.cpp, which names the namespace (KPE_DECODE_ISA). They use
// Eigen and builtins only, no std templates or other inline functions with
// external linkage: a copy compiled for AVX2 here could be the one the
// linker keeps for the whole program (the AVX2 file renames Eigen's
// namespace for the same reason).
#include <Eigen/Core>

#include "engine/decode/ops/cpu_kernels.h"
#include "engine/decode/ops/gelu.h"

namespace kpe::decode::KPE_DECODE_ISA {
namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstMap = Eigen::Map<const RowMatrix>;
using ConstStridedMap = Eigen::Map<const RowMatrix, 0, Eigen::OuterStride<>>;
using StridedMap = Eigen::Map<RowMatrix, 0, Eigen::OuterStride<>>;

// Per-thread scratch that only grows, so blocks reuse warm pages.
float* scratch(RowMatrix& m, int64_t size) {
  if (m.size() < size) m.resize(1, size);
  return m.data();
}

void linear_rows(const float* x, int64_t rows, int64_t in, const float* w, const float* bias, int64_t out,
                 int act, const float* residual, float* y) {
  // The product goes to scratch first: y may alias residual.
  static thread_local RowMatrix product_storage;
  float* p = scratch(product_storage, rows * out);
  Eigen::Map<RowMatrix> product(p, rows, out);
  product.noalias() = ConstMap(x, rows, in) * ConstMap(w, out, in).transpose();
  for (int64_t r = 0; r < rows; ++r) {
    const float* pr = p + r * out;
    const float* rr = residual ? residual + r * out : nullptr;
    float* yr = y + r * out;
    for (int64_t c = 0; c < out; ++c) {
      float v = pr[c] + (bias ? bias[c] : 0.0f);
      if (act == 1) v = v > 0 ? v : 0.0f;
      else if (act == 2) v = gelu_erf(v);
      yr[c] = rr ? v + rr[c] : v;
    }
  }
}

void attention_head(const float* qkv, int64_t length, int64_t width, int64_t head_dim, int64_t head,
                    float* out) {
  static thread_local RowMatrix scores_storage;
  const int64_t stride = 3 * width, col = head * head_dim;
  ConstStridedMap q(qkv + col, length, head_dim, Eigen::OuterStride<>(stride));
  ConstStridedMap k(qkv + width + col, length, head_dim, Eigen::OuterStride<>(stride));
  ConstStridedMap v(qkv + 2 * width + col, length, head_dim, Eigen::OuterStride<>(stride));
  Eigen::Map<RowMatrix> s(scratch(scores_storage, length * length), length, length);
  const float scale = 1.0f / __builtin_sqrtf(static_cast<float>(head_dim));
  s.noalias() = (q * scale) * k.transpose();
  for (int64_t i = 0; i < length; ++i) {
    float* row = s.data() + i * length;
    float m = row[0];
    for (int64_t j = 1; j < length; ++j) m = row[j] > m ? row[j] : m;
    float sum = 0;
    for (int64_t j = 0; j < length; ++j) sum += row[j] = __builtin_expf(row[j] - m);
    const float inv = 1.0f / sum;
    for (int64_t j = 0; j < length; ++j) row[j] *= inv;
  }
  StridedMap(out + col, length, head_dim, Eigen::OuterStride<>(width)).noalias() = s * v;
}

// In double up to the normalised value, two passes (mean, then squared
// deviations): a row around a large mean keeps full float precision (float
// sums lose digits of the mean that x - mean then exposes), for a cost the
// decoder's products dwarf.
void layer_norm_rows(const float* x, int64_t rows, int64_t width, const float* gamma, const float* beta,
                     float eps, float* y) {
  for (int64_t r = 0; r < rows; ++r) {
    const float* xr = x + r * width;
    float* yr = y + r * width;
    double sum = 0;
    for (int64_t c = 0; c < width; ++c) sum += xr[c];
    const double mean = sum / static_cast<double>(width);
    double squares = 0;
    for (int64_t c = 0; c < width; ++c) squares += (xr[c] - mean) * (xr[c] - mean);
    const double inv = 1.0 / __builtin_sqrt(squares / static_cast<double>(width) + eps);
    for (int64_t c = 0; c < width; ++c) yr[c] = static_cast<float>((xr[c] - mean) * inv) * gamma[c] + beta[c];
  }
}

}  // namespace

const CpuKernels kernels{linear_rows, attention_head, layer_norm_rows, KPE_DECODE_ISA_NAME};

}  // namespace kpe::decode::KPE_DECODE_ISA
