// The kernels for x86-64 with AVX2 and FMA (compiled with -mavx2 -mfma). Eigen
// is renamed so that none of its inline functions compiled here is shared
// with (and possibly chosen for) the rest of the program.
#define Eigen kpe_eigen_avx2
#define KPE_DECODE_ISA avx2
#define KPE_DECODE_ISA_NAME "avx2"
#include "engine/decode/ops/cpu_kernels_impl.h"
