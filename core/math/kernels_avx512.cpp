// The AVX-512 variant of the kernels (kernels.h). core/CMakeLists.txt compiles this file with -mavx512f/vl/bw/dq and
// -ffp-contract=off (no FMA: results stay bitwise equal to the portable variant); elsewhere it is empty.
#include "core/math/kernels.h"

namespace blendmap::core::simd {
#if defined(BLENDMAP_HAVE_AVX512_KERNELS) && defined(__AVX512F__)
namespace avx512 {
#define BLENDMAP_SIMD_WIDTH 16
#define BLENDMAP_SIMD_NAME "avx512"
#include "core/math/kernels_impl.inc"
#undef BLENDMAP_SIMD_WIDTH
#undef BLENDMAP_SIMD_NAME
}  // namespace avx512
const Kernels* avx512Kernels() {
  return &avx512::kTable;
}
#else
const Kernels* avx512Kernels() {
  return nullptr;
}
#endif
}  // namespace blendmap::core::simd
