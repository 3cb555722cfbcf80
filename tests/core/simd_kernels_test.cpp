// The vectorised kernels (core/math/kernels.h) against the scalar code they replace, for every instruction set this
// build and this CPU offer: exact equality (==, so only the sign of zero may differ), not a tolerance. Also the BP
// label layout (bp_layout.h) and BpSolver with kernels on vs off.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <climits>
#include <cmath>
#include <limits>
#include <vector>

#include "core/math/kernels.h"
#include "core/math/pose_pair_qp.h"
#include "core/model/feature_graph.h"
#include "core/model/label_set.h"
#include "core/model/patch_costs.h"
#include "core/solve/bp_layout.h"
#include "core/solve/bp_message.h"
#include "core/solve/bp_solver.h"
#include "support/grid_rig.h"
#include "support/oracles.h"

namespace blendmap::core {
namespace {

using test::Rng;

std::vector<simd::Level> levels() {
  std::vector<simd::Level> out;
  for (simd::Level l : {simd::Level::Generic, simd::Level::Avx2, simd::Level::Avx512})
    if (simd::supported(l)) out.push_back(l);
  return out;
}

// Restores the active level when a test switches it.
struct LevelGuard {
  simd::Level saved = simd::activeLevel();
  ~LevelGuard() { simd::setLevel(saved); }
};

// A random symmetric PSD Gram (P by P, column-major, exactly symmetric) from a few random 3-vectors per pose, with
// some degenerate columns: zero poses, repeated poses and parallel poses.
std::vector<float> randomGram(Rng& rng, int P, int rowsOfD, std::vector<float>& diag) {
  Eigen::MatrixXd D(rowsOfD, P);
  for (int p = 0; p < P; ++p)
    for (int k = 0; k < rowsOfD; ++k) D(k, p) = rng.normal() * rng.uniform(0.1, 2.0);
  if (P > 3) {
    D.col(rng.integer(0, P - 1)).setZero();
    D.col(1) = D.col(0);            // d_a == d_b
    D.col(2) = 3.0 * D.col(P - 1);  // parallel
  }
  Eigen::MatrixXf G = (D.transpose() * D).cast<float>();
  for (int q = 0; q < P; ++q)
    for (int a = 0; a < q; ++a) G(q, a) = G(a, q);
  diag.resize(P);
  for (int p = 0; p < P; ++p) diag[p] = G(p, p);
  return std::vector<float>(G.data(), G.data() + G.size());
}

TEST(SimdKernels, PairCostsEqualTheScalarQpBitwise) {
  Rng rng(1);
  for (simd::Level level : levels()) {
    const simd::Kernels& k = simd::kernels(level);
    int compared = 0;
    for (int rep = 0; rep < 60; ++rep) {
      const int P = rep < 20 ? rng.integer(2, 9) : rng.integer(10, 70);
      std::vector<float> diag;
      const std::vector<float> G = randomGram(rng, P, rng.integer(3, 12), diag);
      std::vector<float> b(P);
      for (float& x : b) x = static_cast<float>(rng.normal() * 3.0);
      const float c = static_cast<float>(rng.uniform(0.0, 20.0));
      const float scale = static_cast<float>(rng.uniform(0.1, 3.0));
      for (WeightDomain domain : {WeightDomain::Simplex, WeightDomain::Box}) {
        const int L = P * (P - 1) / 2;
        std::vector<float> got(L + 1, -7.0f);
        k.pairCosts(G.data(), diag.data(), b.data(), c, scale, P, domain == WeightDomain::Simplex, got.data());
        ASSERT_EQ(got[L], -7.0f) << "wrote past the labels";
        int l = 0;
        for (int a = 0; a < P; ++a)
          for (int q = a + 1; q < P; ++q, ++l) {
            const float want =
                scale * fitPosePair<float>(G[a * P + a], G[q * P + a], G[q * P + q], b[a], b[q], c, domain).cost;
            ASSERT_EQ(got[l], want) << k.name << " P " << P << " label (" << a << ", " << q << ")";
            ++compared;
          }
      }
    }
    std::printf("[ %s ] %d pair costs equal to fitPosePair\n", k.name, compared);
  }
}

TEST(SimdKernels, PatchCostModelKernelEqualsReferenceWithMissingSamples) {
  test::GridRigOptions o;
  o.poses = 13;
  const Rig rig = test::makeGridRig(o);
  const std::vector<int> fv = test::gridLattice(o, 3);
  const MeshTopology topo = buildMeshTopology(rig);
  const FeatureGraph graph = buildFeatureGraph(rig, topo, fv);
  Rng rng(2);
  for (WeightDomain domain : {WeightDomain::Simplex, WeightDomain::Box}) {
    CostOptions options;
    options.domain = domain;
    const PatchCostModel model(rig, fv, graph, options);
    Eigen::MatrixXd disp(fv.size(), 3);
    for (int j = 0; j < disp.rows(); ++j)
      for (int k = 0; k < 3; ++k) disp(j, k) = rng.normal();
    for (int j = 0; j < disp.rows(); j += 4) disp.row(j).setConstant(NAN);  // partial Grams
    const FrameProjection frame = model.project(disp);
    ASSERT_FALSE(frame.partialGrams.empty());
    const int L = model.labels().size();
    for (simd::Level level : levels()) {
      LevelGuard guard;
      simd::setLevel(level);
      std::vector<float> fast(L), ref(L);
      for (int i = 0; i < model.numFeatures(); ++i) {
        model.unaryFeature(frame, i, fast.data());
        model.unaryFeatureReference(frame, i, ref.data());
        for (int l = 0; l < L; ++l) ASSERT_EQ(fast[l], ref[l]) << simd::levelName(level) << " feature " << i;
      }
    }
  }
}

enum class HKind { Uniform, Integers, Spiky };

std::vector<float> randomH(Rng& rng, int L, HKind kind) {
  std::vector<float> h(L);
  for (float& x : h) {
    switch (kind) {
      case HKind::Uniform:
        x = static_cast<float>(rng.uniform(-3.0, 5.0));
        break;
      case HKind::Integers:
        x = static_cast<float>(rng.integer(0, 3));
        break;
      case HKind::Spiky:
        x = rng.uniform() < 0.05 ? static_cast<float>(rng.uniform(0, 0.2)) : 1e4f;
        break;
    }
  }
  return h;
}

TEST(BpLayout, EveryLabelHasOneLaneAndRowsAreCirculant) {
  for (int P = 2; P <= 70; ++P) {
    const LabelSet labels(P);
    const BpLayout layout(labels);
    const simd::CirculantShape shape = layout.shape();
    ASSERT_EQ(shape.width % 16, 0);
    ASSERT_GE(shape.width, P);
    ASSERT_EQ(shape.rows, P / 2);
    std::vector<int> seen(layout.size(), 0);
    for (int l = 0; l < labels.size(); ++l) {
      const int lane = layout.lane(l);
      ASSERT_GE(lane, 0);
      ASSERT_EQ(layout.label(lane), l);
      ++seen[lane];
      const int r = lane / shape.width, a = lane % shape.width, b = (a + r + 1) % P;
      ASSERT_TRUE(labels.contains(l, a) && labels.contains(l, b)) << "P " << P << " label " << l;
    }
    int real = 0;
    for (int lane = 0; lane < layout.size(); ++lane) {
      ASSERT_LE(seen[lane], 1);
      ASSERT_EQ(seen[lane] == 1, !layout.isPadding(lane));
      ASSERT_EQ(shape.valid[lane], layout.isPadding(lane) ? 0 : 0x7fffffff);
      ASSERT_EQ(layout.labelOfLane()[lane], layout.isPadding(lane) ? INT_MAX : layout.label(lane));
      real += seen[lane];
    }
    ASSERT_EQ(real, labels.size());
  }
}

TEST(SimdKernels, SendMessageEqualsFastMessageBitwise) {
  Rng rng(3);
  for (simd::Level level : levels()) {
    const simd::Kernels& k = simd::kernels(level);
    int compared = 0;
    // P covers row widths 16, 32, 48, 64 and the generic width, odd and even.
    for (int P : {2, 3, 4, 5, 8, 12, 15, 16, 17, 31, 32, 33, 47, 48, 52, 57, 64, 65, 70}) {
      const LabelSet labels(P);
      const BpLayout layout(labels);
      const int L = labels.size(), S = layout.size();
      std::vector<float> scratch(layout.shape().messageScratch()), A(P), want(L), belief(S), in(S), msg(S), got(L);
      for (HKind kind : {HKind::Uniform, HKind::Integers, HKind::Spiky})
        for (int rep = 0; rep < 4; ++rep) {
          const float ks = rep == 0 ? 0.0f : static_cast<float>(rng.uniform(0.01, 1.5));
          // belief and incoming in compact order; h = belief - incoming.
          const std::vector<float> bc = randomH(rng, L, kind);
          std::vector<float> ic(L), old(L), h(L);
          for (int l = 0; l < L; ++l) {
            ic[l] = static_cast<float>(rng.uniform(0.0, 0.5));
            old[l] = static_cast<float>(rng.uniform(0.0, 0.5));
            h[l] = bc[l] - ic[l];
          }
          fastMessage(labels, h.data(), ks, want.data(), A.data());
          float change = 0.0f;
          for (int l = 0; l < L; ++l) change = std::max(change, std::fabs(want[l] - old[l]));
          layout.gather(bc.data(), belief.data(), std::numeric_limits<float>::infinity());
          layout.gather(ic.data(), in.data(), 0.0f);
          layout.gather(old.data(), msg.data(), 123.0f);  // whatever padding holds must not matter
          const float c = k.sendMessage(layout.shape(), belief.data(), in.data(), ks, msg.data(), scratch.data());
          layout.scatter(msg.data(), got.data());
          for (int l = 0; l < L; ++l) ASSERT_EQ(got[l], want[l]) << k.name << " P " << P << " label " << l;
          ASSERT_EQ(c, change) << k.name << " P " << P;
          for (int lane = 0; lane < S; ++lane) ASSERT_TRUE(std::isfinite(msg[lane])) << "lane " << lane;
          ++compared;
        }
    }
    std::printf("[ %s ] %d messages equal to fastMessage\n", k.name, compared);
  }
}

TEST(SimdKernels, BeliefsTemporalAndArgmin) {
  Rng rng(4);
  for (simd::Level level : levels()) {
    const simd::Kernels& k = simd::kernels(level);
    for (int n : {1, 2, 3, 4, 5, 7, 8, 15, 16, 17, 33, 100, 1792}) {
      std::vector<float> theta(n), out(n);
      std::vector<std::vector<float>> in(5, std::vector<float>(n));
      std::vector<const float*> ptr;
      for (auto& v : in) {
        for (float& x : v) x = static_cast<float>(rng.uniform(0, 1));
        ptr.push_back(v.data());
      }
      for (float& x : theta) x = static_cast<float>(rng.uniform(0, 5));
      for (int count = 0; count <= 5; ++count) {
        k.sumBeliefs(theta.data(), ptr.data(), count, n, out.data());
        for (int l = 0; l < n; ++l) {
          float want = theta[l];
          for (int e = 0; e < count; ++e) want += in[e][l];
          ASSERT_EQ(out[l], want);
        }
      }
    }
    for (int P : {2, 3, 6, 17, 57}) {
      const LabelSet labels(P);
      const BpLayout layout(labels);
      const int L = labels.size(), S = layout.size();
      for (int rep = 0; rep < 20; ++rep) {
        std::vector<float> u(L);
        for (float& x : u) x = static_cast<float>(rep % 2 ? rng.integer(0, 2) : rng.uniform(0, 3));  // ties
        const int prev = rng.integer(0, L - 1);
        const float kt = static_cast<float>(rng.uniform(0, 1));
        std::vector<float> want(u);
        for (int l = 0; l < L; ++l) want[l] += kt * static_cast<float>(labels.distance(l, prev));
        std::vector<float> lanes(S), got(L);
        layout.gather(u.data(), lanes.data(), std::numeric_limits<float>::infinity());
        k.addTemporal(layout.lanePoseA(), layout.lanePoseB(), S, labels.poseA(prev), labels.poseB(prev), kt,
                      lanes.data());
        layout.scatter(lanes.data(), got.data());
        for (int l = 0; l < L; ++l) ASSERT_EQ(got[l], want[l]) << k.name << " P " << P;
        const int first = static_cast<int>(std::min_element(want.begin(), want.end()) - want.begin());
        ASSERT_EQ(k.argminLabel(lanes.data(), layout.labelOfLane(), S), first) << k.name << " P " << P;
      }
    }
  }
}

using Edges = std::vector<std::pair<int, int>>;

TEST(SimdKernels, BpSolverWithKernelsEqualsScalarBpSolver) {
  // Same labels, same sweeps, same change and the same beliefs, frame after frame (warm starts), on loopy graphs.
  Rng rng(5);
  for (simd::Level level : levels()) {
    LevelGuard guard;
    simd::setLevel(level);
    for (int rep = 0; rep < 12; ++rep) {
      const int P = rng.integer(3, 20), F = rng.integer(2, 30);
      const LabelSet labels(P);
      const int L = labels.size();
      Edges edges;
      for (int i = 1; i < F; ++i) edges.emplace_back(i, rng.integer(0, i - 1));
      for (int e = 0; e < F; ++e) edges.emplace_back(rng.integer(0, F - 1), rng.integer(0, F - 1));
      const FeatureGraph graph = graphFromEdges(F, edges);
      BpOptions fastOptions, refOptions;
      fastOptions.maxSweeps = refOptions.maxSweeps = rng.integer(1, 8);
      refOptions.simd = false;
      BpSolver fast(labels, graph, fastOptions), ref(labels, graph, refOptions);
      std::vector<int> prev, tf, tr;
      for (int frame = 0; frame < 4; ++frame) {
        std::vector<float> u(static_cast<size_t>(F) * L);
        for (float& x : u) x = static_cast<float>(rep % 3 == 0 ? rng.integer(0, 3) * 0.25 : rng.uniform(0, 2));
        const double ks = rng.uniform(0.0, 0.8), kt = frame ? rng.uniform(0.0, 0.4) : 0.0;
        const BpFrameStats sf = fast.solveFrame(u.data(), prev, ks, kt, tf);
        const BpFrameStats sr = ref.solveFrame(u.data(), prev, ks, kt, tr);
        ASSERT_EQ(tf, tr) << simd::levelName(level) << " rep " << rep << " frame " << frame;
        ASSERT_EQ(sf.sweeps, sr.sweeps);
        ASSERT_EQ(sf.change, sr.change);
        std::vector<float> bf(L), br(L);
        for (int i = 0; i < F; ++i) {
          fast.beliefs(i, bf.data());
          ref.beliefs(i, br.data());
          for (int l = 0; l < L; ++l) ASSERT_EQ(bf[l], br[l]);
        }
        prev = tf;
      }
    }
  }
}

}  // namespace
}  // namespace blendmap::core
