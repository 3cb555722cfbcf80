#pragma once
// Min-sum messages for the Hamming pose-set cost (method.md, "Min-sum loopy BP and the O(L + n) message").
//
//   m(t) = min_s [ h(s) + k_s S(s, t) ],   S(s, t) = 2 - |s ∩ t|
//
// Because S only takes 0, 1 and 2, and every label sharing a pose with t = {c, d} contains c or d:
//   m({c, d}) = min( h({c, d}), k_s + min(A[c], A[d]), 2 k_s + min_s h(s) ),   A[p] = min over labels containing p
// which costs O(L + P) instead of the textbook O(L^2). The textbook version is kept as the test oracle.

#include <vector>

#include "core/model/label_set.h"

namespace blendmap::core {

/// Fast message: writes m (L values) from h (L values). `scratch` must hold P floats. Returns min(m) before
/// normalisation; with `normalise` the minimum is subtracted so messages stay bounded over sweeps.
float fastMessage(const LabelSet& labels, const float* h, float ks, float* m, float* scratch, bool normalise = true);

/// Textbook O(L^2) message, same contract (test oracle and benchmark baseline).
float naiveMessage(const LabelSet& labels, const float* h, float ks, float* m, bool normalise = true);

}  // namespace blendmap::core
