#pragma once
// Vectorised inner loops of the unary costs and of BP, compiled once per instruction set and chosen at run time.
//
// The default build is portable (x86-64 baseline: SSE2). On x86-64 the same source (kernels_impl.inc) is also
// compiled for AVX2 and for AVX-512 and the best variant the CPU supports is used; BLENDMAP_SIMD=generic|avx2|avx512
// in the environment (or setLevel) forces one. Every kernel performs, per label, the same IEEE operations in the same
// order as the scalar code it replaces (fitPosePair, fastMessage, BpSolver's belief sums), with no FMA contraction;
// min and max are selected exactly as std::min / std::max select. So all variants give bitwise identical results
// (up to the sign of zero) and equal the scalar references; tests/core/simd_kernels_test.cpp pins this.
//
// Label layout (label_set.h): a-major pairs, row a = labels (a, a+1) .. (a, P-1), P - 1 - a of them. Grams are P by
// P, column-major and exactly symmetric (the model mirrors its upper triangle), so G(a, q) for q > a is read down
// column a.

#include <cstddef>

namespace blendmap::core::simd {

/// BP's internal label layout (bp_layout.h), "circulant": label {a, (a + r + 1) mod P} sits in row r at lane a, for
/// r = 0 .. rows - 1 (rows = floor(P / 2)) and a = 0 .. P - 1. Each pose's minimum over its labels is then a lane-wise
/// minimum over rows, straight for one pose of each label and through a rotated read for the other, with no ragged
/// triangle and no per-row horizontal reduction. Rows are `width` lanes (P rounded up to a multiple of 16); lanes
/// a >= P and, for even P, the second half of the last row (it repeats the first) are padding: `valid` is 0x7fffffff
/// on real labels and 0 on padding (an AND with it is fabs and mask at once); theta is +inf there, so padding never
/// reaches a real label, and messages hold whatever finite value the kernel leaves.
struct CirculantShape {
  int poses = 0;               ///< P
  int rows = 0;                ///< floor(P / 2)
  int width = 0;               ///< lanes per row, a multiple of 16, >= P
  const int* valid = nullptr;  ///< rows * width
  int size() const { return rows * width; }
  /// Floats of scratch that sendMessage needs.
  int messageScratch() const { return 2 * rows * width + 4 * width + 16; }
};

enum class Level {
  Generic,  ///< portable baseline (SSE2 on x86-64)
  Avx2,     ///< 256-bit vectors
  Avx512,   ///< 512-bit vectors (AVX-512 F, VL, BW, DQ)
};

struct Kernels {
  const char* name;
  /// Unary costs of one feature for all L labels: out[l] = scale * cost of the pair QP of label l (pose_pair_qp.h)
  /// with Gram `gram` (P by P), its diagonal `diag` (P), projections `b` (P) and c = |rho|^2. `simplex` false = Box.
  void (*pairCosts)(const float* gram, const float* diag, const float* b, float c, float scale, int numPoses,
                    bool simplex, float* out);
  /// out = theta + incoming[0] + incoming[1] + ... (n values each, summed in that order): a BP belief.
  void (*sumBeliefs)(const float* theta, const float* const* incoming, int count, int n, float* out);
  /// One normalised O(L + P) message (bp_message.h, fastMessage) from h = belief - incoming, all three in the
  /// circulant layout, written over `message`; returns the largest |new - old| over real labels. `scratch` holds
  /// shape.messageScratch() floats.
  float (*sendMessage)(const CirculantShape& shape, const float* belief, const float* incoming, float ks,
                       float* message, float* scratch);
  /// theta += kt * S(label, {pa, pb}) over n lanes whose labels' poses are lanePoseA/B (as floats): BpSolver's
  /// temporal term.
  void (*addTemporal)(const float* lanePoseA, const float* lanePoseB, int n, int pa, int pb, float kt, float* theta);
  /// The smallest label among the lanes where v is minimal (labelOfLane: INT_MAX on padding), i.e. the answer of
  /// std::min_element over the labels in their own order.
  int (*argminLabel)(const float* v, const int* labelOfLane, int n);
};

/// The kernels in use (chosen on first call: BLENDMAP_SIMD, else the best the CPU supports).
const Kernels& kernels();
/// The kernels of one level; throws Error if this build or this CPU lacks it.
const Kernels& kernels(Level level);
bool supported(Level level);
Level activeLevel();
/// Switches the kernels in use (tests and benchmarks compare levels). Not thread-safe against running solves.
void setLevel(Level level);
const char* levelName(Level level);

// The per-level tables (kernels_generic.cpp, kernels_avx2.cpp, kernels_avx512.cpp).
const Kernels& genericKernels();
const Kernels* avx2Kernels();    ///< nullptr when not compiled in
const Kernels* avx512Kernels();  ///< nullptr when not compiled in

}  // namespace blendmap::core::simd
