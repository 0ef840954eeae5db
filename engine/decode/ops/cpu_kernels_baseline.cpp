// The kernels for any CPU of the target (baseline x86-64: SSE2).
#define KPE_DECODE_ISA baseline
#define KPE_DECODE_ISA_NAME "baseline"
#include "engine/decode/ops/cpu_kernels_impl.h"
