// End-to-end recovery on a synthetic rig: a take generated exactly from known, piecewise-constant pose sets and
// weights per face region must come back from the Retargeter; with noise BP must flip fewer labels than the
// independent baseline. Also PatchCostModel's unary against a dense computation written out here.
//
// What is identifiable, precisely. Feature i's unary only sees its patch N_i. If every marker of N_i belongs to one
// region, rho_i = wa d_a + wb d_b exactly for the region's pair (a, b), so R_i(true) = 0. Any other label t has
// R_i(t) >= LB_i(t), the residual of the *unconstrained* least-squares fit with t's two poses (computed here with a
// QR decomposition, independently of the closed-form QP). So:
//  - the independent argmin is the true label whenever LB_i(t) > 0 for all t != true (we require a margin);
//  - BP's belief gap b_i(t) - b_i(true) >= R_i(t) - R_i(true) - S(t, true) (k_t + k_s deg_i), because the temporal
//    term obeys the triangle inequality and every message is k_s-Lipschitz in the Hamming distance; so BP must pick
//    the true label whenever LB_i(t) > S(t, true) (k_t + k_s deg_i) for all t != true, however far it converged;
//  - the weights are the unique QP minimiser when d_a, d_b are linearly independent on the patch (and they are interior
//    to the simplex by construction).
// Patches that straddle two regions are not explained by any single pose pair and are not asserted on.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/metrics/metrics.h"
#include "core/model/feature_graph.h"
#include "core/model/patch_costs.h"
#include "core/retarget/retargeter.h"
#include "support/grid_rig.h"
#include "support/oracles.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

using test::Rng;

constexpr int kFrames = 24;

struct Truth {
  int a, b;  ///< a < b
  double wa, wb;
};

// Region 0 = left half of the face, region 1 = right half. Frame 0 is the neutral (alignment's reference).
Truth truthOf(int region, int f) {
  Truth t{0, 1, 0.0, 0.0};
  if (f == 0) return t;
  if (region == 0) {
    t.a = f < 12 ? 0 : 2;
    t.b = f < 12 ? 3 : 5;
  } else {
    if (f < 8)
      t.a = 1, t.b = 4;
    else if (f < 16)
      t.a = 6, t.b = 7;
    else
      t.a = 1, t.b = 6;  // shares one pose with each earlier set
  }
  t.wa = 0.525 + 0.075 * std::sin(0.4 * f + region);
  t.wb = 0.34 + 0.05 * std::cos(0.3 * f + 2 * region);
  return t;
}

struct Scene {
  test::GridRigOptions options;
  Rig rig;
  std::vector<int> markerVertices;
  std::vector<int> region;  ///< per marker
  Take take;
};

Scene makeScene(double noise, uint32_t noiseSeed) {
  Scene s;
  s.options.poses = 8;
  s.options.bumpsPerPose = 3;
  s.options.bumpSigmaMin = 4.0;
  s.options.bumpSigmaMax = 6.0;
  s.options.seed = 5;
  // Poses 0, 2, 3, 5 act on the left half (region 0), poses 1, 4, 6, 7 on the right half (region 1).
  s.options.poseCentreColumn = {5, 14, 5, 5, 14, 5, 14, 14};
  s.rig = test::makeGridRig(s.options);
  const int lattice[] = {1, 4, 8, 11, 15, 18};
  for (int r : lattice)
    for (int ci = 0; ci < 6; ++ci) {
      s.markerVertices.push_back(test::gridVertex(s.options, r, lattice[ci]));
      s.region.push_back(ci < 3 ? 0 : 1);
    }
  const int nm = static_cast<int>(s.markerVertices.size());
  s.take.source = "synthetic-take";
  s.take.fps = 30.0;
  for (int v : s.markerVertices) s.take.markerNames.push_back("v" + std::to_string(v));
  Rng rng(noiseSeed);
  for (int f = 0; f < kFrames; ++f) {
    Eigen::MatrixXd P(nm, 3);
    for (int m = 0; m < nm; ++m) {
      const Truth t = truthOf(s.region[m], f);
      const int v = s.markerVertices[m];
      P.row(m) = s.rig.neutral.row(v) + t.wa * s.rig.deltas[t.a].row(v) + t.wb * s.rig.deltas[t.b].row(v);
      if (f > 0 && noise > 0)
        for (int k = 0; k < 3; ++k) P(m, k) += noise * rng.normal();
    }
    s.take.frameNumbers.push_back(f);
    s.take.positions.push_back(P);
  }
  return s;
}

RetargetSetup rigSpaceSetup() {
  RetargetSetup setup;
  // The take is generated in rig space without head motion. Every marker of this rig moves, so the automatic stable
  // markers would not be stable: per-frame stabilisation is tested in alignment_test, not here.
  setup.alignment.stabilize = false;
  // The margins below are derived with method.md's rig sigma^2 (cost_scale_test covers the take-relative one).
  setup.cost.scale = CostScale::Rig;
  setup.threads = 1;
  return setup;
}

// sigma^2 of method.md, computed here: mean over features and poses of |P_p(v_i) - P0(v_i)|^2.
double explicitSigma2(const Rig& rig, const std::vector<int>& featureVertices) {
  double s = 0;
  for (int v : featureVertices)
    for (const auto& d : rig.deltas) s += d.row(v).squaredNorm();
  return s / (featureVertices.size() * rig.deltas.size());
}

struct PatchStack {
  Eigen::VectorXd rho;
  Eigen::MatrixXd A;  ///< 3k by 2: [d_a d_b]
};

// Stacks the patch's present markers for the poses a, b. `disp` is F by 3 (NaN rows missing).
PatchStack stackPatch(const Rig& rig, const std::vector<int>& fv, const std::vector<int>& patch,
                      const Eigen::MatrixXd& disp, int a, int b) {
  std::vector<int> present;
  for (int j : patch)
    if (!std::isnan(disp(j, 0))) present.push_back(j);
  PatchStack s;
  s.rho.resize(3 * present.size());
  s.A.resize(3 * present.size(), 2);
  for (size_t k = 0; k < present.size(); ++k)
    for (int x = 0; x < 3; ++x) {
      s.rho[3 * k + x] = disp(present[k], x);
      s.A(3 * k + x, 0) = rig.deltas[a](fv[present[k]], x);
      s.A(3 * k + x, 1) = rig.deltas[b](fv[present[k]], x);
    }
  return s;
}

double unconstrainedResidual(const PatchStack& s) {
  const Eigen::VectorXd x = s.A.colPivHouseholderQr().solve(s.rho);
  return (s.rho - s.A * x).squaredNorm();
}

double constrainedMinimum(const PatchStack& st) {
  const long double gaa = st.A.col(0).squaredNorm(), gab = st.A.col(0).dot(st.A.col(1)),
                    gbb = st.A.col(1).squaredNorm();
  const long double ba = st.rho.dot(st.A.col(0)), bb = st.rho.dot(st.A.col(1)), c = st.rho.squaredNorm();
  auto f = [&](long double wa, long double wb) {
    return c - 2 * (wa * ba + wb * bb) + wa * wa * gaa + 2 * wa * wb * gab + wb * wb * gbb;
  };
  return static_cast<double>(test::gridMinimiseQuadratic(test::Region::Simplex, f, gaa, gab, gbb, 16).refined);
}

struct Identifiability {
  bool pure = false;        ///< the whole patch is in one region
  double margin = 0;        ///< min over t != true of LB(t), normalised
  bool bpProvable = false;  ///< LB(t) > S(t, true) (k_t + k_s deg) for every t != true
  double conditioning = 0;  ///< smallest / largest singular value of [d_a d_b] on the patch
};

Identifiability identifiability(const Scene& s, const Retargeter& r, int i, int f, double ks, double kt) {
  Identifiability id;
  const std::vector<int> patch = r.graph().patch(i);
  id.pure = true;
  for (int j : patch) id.pure = id.pure && s.region[j] == s.region[i];
  if (!id.pure) return id;
  const Truth truth = truthOf(s.region[i], f);
  const Eigen::MatrixXd disp = r.featureDisplacements(f);
  const double norm = 1.0 / (patch.size() * explicitSigma2(s.rig, r.featureVertices()));
  const auto pairs = test::enumeratePosePairs(s.rig.numPoses());
  const std::pair<int, int> tp(truth.a, truth.b);
  const int deg = static_cast<int>(r.graph().neighbours[i].size());
  id.margin = INFINITY;
  id.bpProvable = true;
  for (const auto& t : pairs) {
    if (t == tp) continue;
    const PatchStack st = stackPatch(s.rig, r.featureVertices(), patch, disp, t.first, t.second);
    double lb = norm * unconstrainedResidual(st);
    // The unconstrained residual is a cheap lower bound; where it is not enough, the constrained minimum from the
    // grid oracle (minus a safety margin for its own accuracy) is the sharper one.
    if (!(lb > test::poseSetDistance(t, tp) * (kt + ks * deg) + 1e-4))
      lb = std::max(lb, norm * constrainedMinimum(st) - 1e-7);
    id.margin = std::min(id.margin, lb);
    id.bpProvable = id.bpProvable && lb > test::poseSetDistance(t, tp) * (kt + ks * deg) + 1e-4;
  }
  const PatchStack truthStack = stackPatch(s.rig, r.featureVertices(), patch, disp, truth.a, truth.b);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(truthStack.A);
  id.conditioning = svd.singularValues()[1] / svd.singularValues()[0];
  return id;
}

TEST(Recovery, CleanTakeRecoversLabelsAndWeights) {
  const Scene s = makeScene(0.0, 1);
  Retargeter r(test::shared(s.rig), test::shared(s.take), s.markerVertices, rigSpaceSetup());
  ASSERT_EQ(r.numFeatures(), static_cast<int>(s.markerVertices.size()));
  EXPECT_NEAR(r.costs().sigma2(), explicitSigma2(s.rig, r.featureVertices()), 1e-12 * r.costs().sigma2());
  const LabelSet& labels = r.labels();

  SolveParams independent;
  independent.solver = SolverKind::Independent;
  const TakeSolution ind = r.solve(independent);
  SolveParams bp;
  bp.solver = SolverKind::Bp;
  bp.ks = bp.kt = 0.1;
  const TakeSolution bps = r.solve(bp);
  SolveParams bpWeak = bp;
  bpWeak.ks = bpWeak.kt = 0.01;
  const TakeSolution bpw = r.solve(bpWeak);

  int pure = 0, identifiable = 0, bpProvable = 0, bpWeakProvable = 0, weightChecks = 0, bpPureCorrect = 0;
  for (int f = 1; f < kFrames; ++f) {
    for (int i = 0; i < r.numFeatures(); ++i) {
      const Identifiability id = identifiability(s, r, i, f, bp.ks, bp.kt);
      if (!id.pure) continue;
      ++pure;
      const Truth truth = truthOf(s.region[i], f);
      const int trueLabel = labels.index(truth.a, truth.b);
      // The data were generated from the true pair: its unary is 0 (float rounding aside).
      const auto costs = r.frameCosts(f);
      EXPECT_LT(costs->unary[static_cast<size_t>(i) * labels.size() + trueLabel], 1e-5) << "f " << f << " i " << i;
      bpPureCorrect += bps.frames[f].pairs().labels[i] == trueLabel;
      if (id.margin > 1e-3) {
        ++identifiable;
        EXPECT_EQ(ind.frames[f].pairs().labels[i], trueLabel) << "independent, frame " << f << " feature " << i;
        if (id.conditioning > 0.05) {
          ++weightChecks;
          EXPECT_NEAR(ind.frames[f].pairs().wa[i], truth.wa, 2e-3) << "frame " << f << " feature " << i;
          EXPECT_NEAR(ind.frames[f].pairs().wb[i], truth.wb, 2e-3) << "frame " << f << " feature " << i;
        }
      }
      if (id.bpProvable) {
        ++bpProvable;
        EXPECT_EQ(bps.frames[f].pairs().labels[i], trueLabel) << "BP k = 0.1, frame " << f << " feature " << i;
      }
      if (identifiability(s, r, i, f, bpWeak.ks, bpWeak.kt).bpProvable) {
        ++bpWeakProvable;
        EXPECT_EQ(bpw.frames[f].pairs().labels[i], trueLabel) << "BP k = 0.01, frame " << f << " feature " << i;
        if (id.conditioning > 0.05) {
          EXPECT_NEAR(bpw.frames[f].pairs().wa[i], truth.wa, 2e-3);
          EXPECT_NEAR(bpw.frames[f].pairs().wb[i], truth.wb, 2e-3);
        }
      }
    }
  }
  // With the paper's k = 0.1 the normalised unary margins (typically 0.01..0.1 here) are smaller than the coupling, so
  // the true labelling is not the energy minimum and exact recovery is not expected; what must hold is that BP's
  // labelling is at least as good as the true one under the energy it minimises (given its own previous frame).
  int bpBelowTruth = 0;
  for (int f = 0; f < kFrames; ++f) {
    std::vector<int> truthLabels(r.numFeatures());
    for (int i = 0; i < r.numFeatures(); ++i) {
      const Truth t = truthOf(s.region[i], f);
      truthLabels[i] = labels.index(t.a, t.b);
    }
    const std::vector<int> none;
    const std::vector<int>& prev = f > 0 ? bps.frames[f - 1].pairs().labels : none;
    const float* u = r.frameCosts(f)->unary.data();
    const double eb = frameEnergy(labels, r.graph(), u, bps.frames[f].pairs().labels, prev, bp.ks, bp.kt).total();
    const double et = frameEnergy(labels, r.graph(), u, truthLabels, prev, bp.ks, bp.kt).total();
    EXPECT_LE(eb, et + 1e-4) << "frame " << f;
    EXPECT_NEAR(eb, bps.frames[f].energy().total(), 1e-9) << "the reported energy is the energy of the labels";
    bpBelowTruth += eb < et - 1e-4;
  }
  const int samples = (kFrames - 1) * r.numFeatures();
  std::printf(
      "[ recovery ] %d (feature, frame) samples: %d with a single-region patch, %d identifiable (independent), "
      "%d with weights checked, %d provable for BP k=0.1 and %d for k=0.01; BP k=0.1 right on %d of the "
      "single-region samples; BP k=0.1 energy below the truth's on %d of %d frames\n",
      samples, pure, identifiable, weightChecks, bpProvable, bpWeakProvable, bpPureCorrect, bpBelowTruth, kFrames);
  // Keep the test meaningful: most single-region samples must actually be checked.
  EXPECT_GT(pure, samples / 3);
  EXPECT_GT(identifiable, pure * 3 / 4);
  EXPECT_GT(weightChecks, identifiable / 2);
  EXPECT_GT(bpWeakProvable, pure / 3);
}

TEST(Recovery, NoisyTakeBpFlipsLessThanIndependent) {
  const Scene clean = makeScene(0.0, 1);
  // Noise: a fraction of the typical pose displacement at the markers.
  const double sigma = std::sqrt(explicitSigma2(clean.rig, clean.markerVertices));
  for (double fraction : {0.03, 0.08}) {
    const Scene s = makeScene(fraction * sigma, 77);
    Retargeter r(test::shared(s.rig), test::shared(s.take), s.markerVertices, rigSpaceSetup());
    SolveParams independent;
    independent.solver = SolverKind::Independent;
    SolveParams bp;
    bp.ks = bp.kt = 0.1;
    const TakeSolution ind = r.solve(independent), bps = r.solve(bp);
    std::vector<std::vector<int>> li, lb;
    for (int f = 0; f < kFrames; ++f) {
      li.push_back(ind.frames[f].pairs().labels);
      lb.push_back(bps.frames[f].pairs().labels);
    }
    TakeMetrics mi, mb;
    labelMetrics(li, r.graph(), r.labels(), mi);
    labelMetrics(lb, r.graph(), r.labels(), mb);
    // The truth itself flips only where a region switches pose sets.
    std::vector<std::vector<int>> lt(kFrames, std::vector<int>(r.numFeatures()));
    for (int f = 0; f < kFrames; ++f)
      for (int i = 0; i < r.numFeatures(); ++i) {
        const Truth t = truthOf(s.region[i], f);
        lt[f][i] = r.labels().index(t.a, t.b);
      }
    TakeMetrics mt;
    labelMetrics(lt, r.graph(), r.labels(), mt);
    std::printf(
        "[ noise %.0f%% of sigma ] label flips: independent %.3f, BP %.3f, truth %.3f; edge discontinuity: "
        "independent %.3f, BP %.3f; poses/frame: independent %.1f, BP %.1f\n",
        100 * fraction, mi.labelFlips, mb.labelFlips, mt.labelFlips, mi.edgeDiscontinuity, mb.edgeDiscontinuity,
        mi.posesPerFrame, mb.posesPerFrame);
    EXPECT_LT(mb.labelFlips, mi.labelFlips) << "noise " << fraction;
    EXPECT_LT(mb.edgeDiscontinuity, mi.edgeDiscontinuity) << "noise " << fraction;
    RecordProperty("flips_independent_" + std::to_string(fraction), std::to_string(mi.labelFlips));
    RecordProperty("flips_bp_" + std::to_string(fraction), std::to_string(mb.labelFlips));
  }
}

// Unary of every feature and label against a dense computation: stack the patch's present markers, minimise the QP
// by grid search (support/oracles.h), divide by |present| sigma^2 (or not, without normalisation).
void checkUnaryAgainstDense(const Rig& rig, const std::vector<int>& fv, const FeatureGraph& graph,
                            const CostOptions& options, const Eigen::MatrixXd& disp, const std::string& what) {
  const PatchCostModel model(rig, fv, graph, options);
  const double sigma2 = explicitSigma2(rig, fv);
  const FrameProjection proj = model.project(disp);
  const int L = model.labels().size();
  std::vector<float> unary(static_cast<size_t>(model.numFeatures()) * L);
  model.unary(proj, unary.data());
  const auto pairs = test::enumeratePosePairs(rig.numPoses());
  const test::Region region = options.domain == WeightDomain::Simplex ? test::Region::Simplex : test::Region::Box;
  double worst = 0;
  for (int i = 0; i < model.numFeatures(); ++i) {
    const std::vector<int> patch = graph.patch(i);
    int present = 0;
    for (int j : patch) present += !std::isnan(disp(j, 0));
    ASSERT_EQ(proj.present[i], present) << what;
    for (int l = 0; l < L; ++l) {
      const float u = unary[static_cast<size_t>(i) * L + l];
      if (present == 0) {
        ASSERT_EQ(u, 0.0f) << what << ": a patch with no marker present costs nothing";
        continue;
      }
      const PatchStack st = stackPatch(rig, fv, patch, disp, pairs[l].first, pairs[l].second);
      long double gaa = st.A.col(0).squaredNorm(), gab = st.A.col(0).dot(st.A.col(1)), gbb = st.A.col(1).squaredNorm();
      long double ba = st.rho.dot(st.A.col(0)), bb = st.rho.dot(st.A.col(1)), c = st.rho.squaredNorm();
      auto f = [&](long double wa, long double wb) {
        return c - 2 * (wa * ba + wb * bb) + wa * wa * gaa + 2 * wa * wb * gab + wb * wb * gbb;
      };
      const test::GridMinimum g = test::gridMinimiseQuadratic(region, f, gaa, gab, gbb);
      const double n = options.scale != CostScale::Raw ? 1.0 / (present * sigma2) : 1.0;
      const double expected = static_cast<double>(g.refined) * n;
      const double scale = std::pow(std::sqrt(static_cast<double>(c)) + std::sqrt(static_cast<double>(gaa)) +
                                        std::sqrt(static_cast<double>(gbb)),
                                    2) *
                           n;
      ASSERT_NEAR(u, expected, 2e-5 * scale) << what << ": feature " << i << " label " << l;
      worst = std::max(worst, std::fabs(u - expected) / scale);
      // fit() agrees with the unary and its weights reproduce the cost from the stacked vectors.
      const PairFit<float> fit = model.fit(proj, i, l);
      ASSERT_NEAR(fit.cost, u, 1e-6 * scale) << what;
      const Eigen::Vector2d w(fit.wa, fit.wb);
      ASSERT_NEAR((st.rho - st.A * w).squaredNorm() * n, u, 2e-5 * scale) << what;
    }
  }
  std::printf("[ unary %s ] worst |unary - dense| = %.3g of the cost scale\n", what.c_str(), worst);
}

TEST(Recovery, PatchCostUnaryMatchesDenseComputation) {
  const Scene s = makeScene(0.0, 1);
  Retargeter r(test::shared(s.rig), test::shared(s.take), s.markerVertices, rigSpaceSetup());
  const std::vector<int>& fv = r.featureVertices();
  Rng rng(3);
  // A frame of the take, a random displacement, and the same with missing markers (NaN rows, one patch emptied).
  std::vector<std::pair<std::string, Eigen::MatrixXd>> frames;
  frames.emplace_back("take frame", r.featureDisplacements(13));
  Eigen::MatrixXd random = r.featureDisplacements(5);
  for (int j = 0; j < random.rows(); ++j)
    for (int k = 0; k < 3; ++k) random(j, k) += 0.3 * rng.normal();
  frames.emplace_back("random", random);
  Eigen::MatrixXd missing = random;
  for (int j = 0; j < missing.rows(); ++j)
    if (rng.uniform() < 0.25) missing.row(j).setConstant(NAN);
  for (int j : r.graph().patch(7)) missing.row(j).setConstant(NAN);
  frames.emplace_back("missing", missing);
  for (const auto& [name, disp] : frames) {
    checkUnaryAgainstDense(s.rig, fv, r.graph(), CostOptions{}, disp, name + " simplex");
    CostOptions box;
    box.domain = WeightDomain::Box;
    checkUnaryAgainstDense(s.rig, fv, r.graph(), box, disp, name + " box");
    CostOptions raw;
    raw.scale = CostScale::Raw;
    checkUnaryAgainstDense(s.rig, fv, r.graph(), raw, disp, name + " raw");
  }
}

}  // namespace
}  // namespace blendmap::core
