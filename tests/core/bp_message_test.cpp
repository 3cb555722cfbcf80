// The O(L + P) min-sum message against the O(L^2) textbook message and against a third, fully explicit
// implementation written here from the pose sets themselves: m(t) = min_s h(s) + k_s (2 - |s ∩ t|).

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "core/model/label_set.h"
#include "core/solve/bp_message.h"
#include "support/oracles.h"

namespace blendmap::core {
namespace {

using test::Rng;

// Explicit oracle: labels enumerated here (a-major pairs), intersections counted with std::set, double arithmetic.
std::vector<double> explicitMessage(int numPoses, const std::vector<float>& h, double ks, bool normalise) {
  const auto pairs = test::enumeratePosePairs(numPoses);
  std::vector<double> m(pairs.size());
  for (size_t t = 0; t < pairs.size(); ++t) {
    const std::set<int> T = {pairs[t].first, pairs[t].second};
    double best = INFINITY;
    for (size_t s = 0; s < pairs.size(); ++s) {
      int shared = 0;
      for (int p : {pairs[s].first, pairs[s].second}) shared += static_cast<int>(T.count(p));
      best = std::min(best, static_cast<double>(h[s]) + ks * (2 - shared));
    }
    m[t] = best;
  }
  if (normalise) {
    const double lo = *std::min_element(m.begin(), m.end());
    for (double& v : m) v -= lo;
  }
  return m;
}

enum class HKind { Uniform, Integers, Spiky };

std::vector<float> randomH(Rng& rng, int L, HKind kind) {
  std::vector<float> h(L);
  for (int l = 0; l < L; ++l) {
    switch (kind) {
      case HKind::Uniform:
        h[l] = static_cast<float>(rng.uniform(-3.0, 5.0));
        break;
      case HKind::Integers:
        h[l] = static_cast<float>(rng.integer(0, 3));
        break;  // many ties
      case HKind::Spiky:
        h[l] = rng.uniform() < 0.05 ? static_cast<float>(rng.uniform(0, 0.2)) : 1e4f;
        break;
    }
  }
  return h;
}

TEST(BpMessage, LabelSetMatchesExplicitPairs) {
  for (int P : {2, 3, 5, 20, 57}) {
    LabelSet labels(P);
    const auto pairs = test::enumeratePosePairs(P);
    ASSERT_EQ(labels.size(), static_cast<int>(pairs.size()));
    ASSERT_EQ(labels.size(), P * (P - 1) / 2);
    for (int l = 0; l < labels.size(); ++l) {
      ASSERT_EQ(labels.poseA(l), pairs[l].first);
      ASSERT_EQ(labels.poseB(l), pairs[l].second);
      ASSERT_EQ(labels.index(pairs[l].first, pairs[l].second), l);
      ASSERT_EQ(labels.index(pairs[l].second, pairs[l].first), l);
    }
    Rng rng(static_cast<uint32_t>(P));
    for (int n = 0; n < 2000; ++n) {
      const int s = rng.integer(0, labels.size() - 1), t = rng.integer(0, labels.size() - 1);
      ASSERT_EQ(labels.distance(s, t), test::poseSetDistance(pairs[s], pairs[t]));
    }
  }
}

TEST(BpMessage, FastEqualsNaiveAndExplicit) {
  const float tiny = 1e-6f;
  Rng rng(7);
  int compared = 0;
  for (int P : {2, 3, 5, 20, 57}) {
    LabelSet labels(P);
    const int L = labels.size();
    const int repeats = P >= 57 ? 2 : (P >= 20 ? 6 : 40);
    for (float ks : {0.0f, tiny, 0.1f, 1e6f, 1e30f}) {
      for (HKind kind : {HKind::Uniform, HKind::Integers, HKind::Spiky}) {
        for (int rep = 0; rep < repeats; ++rep) {
          const std::vector<float> h = randomH(rng, L, kind);
          for (bool normalise : {false, true}) {
            std::vector<float> fast(L), naive(L), scratch(P);
            const float fastMin = fastMessage(labels, h.data(), ks, fast.data(), scratch.data(), normalise);
            const float naiveMin = naiveMessage(labels, h.data(), ks, naive.data(), normalise);
            const std::vector<double> oracle = explicitMessage(P, h, ks, normalise);
            // Both library messages evaluate the same float sums (h + k_s, h + 2 k_s): they must agree exactly.
            ASSERT_EQ(fastMin, naiveMin) << "P " << P << " ks " << ks;
            double oracleMin = INFINITY;
            if (!normalise) oracleMin = *std::min_element(oracle.begin(), oracle.end());
            for (int t = 0; t < L; ++t) {
              ASSERT_EQ(fast[t], naive[t]) << "P " << P << " ks " << ks << " label " << t;
              const double tol = 1e-6 * (1.0 + std::fabs(oracle[t]) + (normalise ? std::fabs(fastMin) : 0.0));
              ASSERT_NEAR(fast[t], oracle[t], tol) << "P " << P << " ks " << ks << " label " << t;
            }
            if (normalise) {
              EXPECT_EQ(*std::min_element(fast.begin(), fast.end()), 0.0f);
            } else {
              EXPECT_NEAR(fastMin, oracleMin, 1e-6 * (1.0 + std::fabs(oracleMin)));
            }
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 1000);
}

TEST(BpMessage, MessageStructure) {
  // Independent facts of the Hamming message: m(t) <= h(t), m(t) <= min h + 2 k_s, and m is 1-Lipschitz in the
  // Hamming metric scaled by k_s: |m(s) - m(t)| <= k_s S(s, t).
  Rng rng(99);
  const int P = 6;
  LabelSet labels(P);
  const int L = labels.size();
  for (int rep = 0; rep < 200; ++rep) {
    const std::vector<float> h = randomH(rng, L, HKind::Uniform);
    const float ks = static_cast<float>(rng.uniform(0.0, 2.0));
    std::vector<float> m(L), scratch(P);
    fastMessage(labels, h.data(), ks, m.data(), scratch.data(), false);
    const float hmin = *std::min_element(h.begin(), h.end());
    for (int t = 0; t < L; ++t) {
      ASSERT_LE(m[t], h[t]);
      ASSERT_LE(m[t], hmin + 2 * ks + 1e-6f);
      ASSERT_GE(m[t], hmin - 1e-6f);
      for (int s = 0; s < L; ++s) ASSERT_LE(std::fabs(m[s] - m[t]), ks * labels.distance(s, t) + 1e-5f);
    }
  }
}

}  // namespace
}  // namespace blendmap::core
