#include "engine/decode/ops/cpu_kernels.h"

namespace kpe::decode {

const CpuKernels& cpu_kernels() {
#if defined(KPE_DECODE_AVX2)
  static const bool avx2_fma = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (avx2_fma) return avx2::kernels;
#endif
  return baseline::kernels;
}

}  // namespace kpe::decode
