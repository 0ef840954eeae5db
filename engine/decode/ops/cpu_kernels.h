// The inner loops of the decoder ops on the CPU, built twice: for AVX2+FMA
// and for baseline x86-64 (and whatever other target this is). cpu_kernels()
// picks, once, what the running CPU has; the ops in this folder split the work
// across the pool and call these on each piece.
#pragma once

#include <cstdint>

namespace kpe::decode {

struct CpuKernels {
  // linear over `rows` consecutive rows (the pointers are at the block's
  // first row); act as Activation.
  void (*linear_rows)(const float* x, int64_t rows, int64_t in, const float* w, const float* bias,
                      int64_t out, int act, const float* residual, float* y);
  // One (sequence, head): q | k | v of `length` frames at qkv (row stride
  // 3 * width), head `head` of head_dim columns, written to out (stride width).
  void (*attention_head)(const float* qkv, int64_t length, int64_t width, int64_t head_dim, int64_t head,
                         float* out);
  void (*layer_norm_rows)(const float* x, int64_t rows, int64_t width, const float* gamma, const float* beta,
                          float eps, float* y);
  const char* isa;  // "avx2" or "baseline"
};

const CpuKernels& cpu_kernels();

namespace avx2 {
extern const CpuKernels kernels;
}
namespace baseline {
extern const CpuKernels kernels;
}

}  // namespace kpe::decode
