// The portable variant of the kernels (kernels.h): the target's baseline instruction set (SSE2 on x86-64).
#include "core/math/kernels.h"

namespace blendmap::core::simd {
namespace generic {
#define BLENDMAP_SIMD_WIDTH 4
#define BLENDMAP_SIMD_NAME "generic"
#include "core/math/kernels_impl.inc"
#undef BLENDMAP_SIMD_WIDTH
#undef BLENDMAP_SIMD_NAME
}  // namespace generic

const Kernels& genericKernels() {
  return generic::kTable;
}

}  // namespace blendmap::core::simd
