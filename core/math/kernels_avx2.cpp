// The AVX2 variant of the kernels (kernels.h). core/CMakeLists.txt compiles this file with -mavx2 and
// -ffp-contract=off (no FMA: results stay bitwise equal to the portable variant); elsewhere it is empty.
#include "core/math/kernels.h"

namespace blendmap::core::simd {
#if defined(BLENDMAP_HAVE_AVX2_KERNELS) && defined(__AVX2__)
namespace avx2 {
#define BLENDMAP_SIMD_WIDTH 8
#define BLENDMAP_SIMD_NAME "avx2"
#include "core/math/kernels_impl.inc"
#undef BLENDMAP_SIMD_WIDTH
#undef BLENDMAP_SIMD_NAME
}  // namespace avx2
const Kernels* avx2Kernels() {
  return &avx2::kTable;
}
#else
const Kernels* avx2Kernels() {
  return nullptr;
}
#endif
}  // namespace blendmap::core::simd
