// The global solve's L1 / L2 regularisation (core/align/pose_weight_fit.h, core/retarget/global_solver.h) and its
// choice by cross-validation (core/retarget/global_regularisation.h), against independent oracles: the regularised
// objective written out in full and minimised by projected gradient descent and by a brute-force grid on a 2-pose
// rig, its KKT conditions, the l1 at which every weight vanishes, a CV error recomputed by hand, and synthetic takes
// whose truth is known (heavy noise must make the CV regularise and beat the plain solve against the truth; exact
// data must leave it unregularised).

#include "core/retarget/global_regularisation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/align/pose_weight_fit.h"
#include "core/math/bounded_qp.h"
#include "core/retarget/retargeter.h"
#include "core/util/json.h"
#include "support/grid_rig.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap::core {
namespace {

struct Problem {
  Rig rig;
  std::vector<int> vertices;
  Eigen::MatrixXd displacement;  // #markers by 3
  Eigen::MatrixXd A;             // 3M by P, written out
  Eigen::VectorXd r;             // 3M
};

Problem makeProblem(int poses, uint32_t seed) {
  test::GridRigOptions o;
  o.rows = o.cols = 10;
  o.poses = poses;
  o.seed = seed;
  Problem p;
  p.rig = test::makeGridRig(o);
  p.vertices = test::gridLattice(o, 3);
  test::Rng rng(seed + 1);
  Eigen::VectorXd truth(poses);
  for (int q = 0; q < poses; ++q) truth[q] = rng.uniform(-0.2, 1.2);
  const Eigen::MatrixXd mesh = p.rig.evaluate(truth);
  const int nm = static_cast<int>(p.vertices.size());
  p.displacement.resize(nm, 3);
  p.A.resize(3 * nm, poses);
  p.r.resize(3 * nm);
  for (int m = 0; m < nm; ++m)
    for (int c = 0; c < 3; ++c) {
      const int v = p.vertices[m];
      p.displacement(m, c) = mesh(v, c) - p.rig.neutral(v, c) + 0.1 * rng.normal();
      for (int q = 0; q < poses; ++q) p.A(3 * m + c, q) = p.rig.deltas[q](v, c);
      p.r[3 * m + c] = p.displacement(m, c);
    }
  return p;
}

// The regularised objective, written out: s |A w - r|^2 + lambda |w - prev|^2 + l1 sum |w| + l2 |w|^2.
double objective(const Problem& p, double s, double lambda, const Eigen::VectorXd& prev, double l1, double l2,
                 const Eigen::VectorXd& w) {
  return s * (p.A * w - p.r).squaredNorm() + lambda * (w - prev).squaredNorm() + l1 * w.cwiseAbs().sum() +
         l2 * w.squaredNorm();
}

// Projected gradient descent on [0, 1]^P with a fixed step below 1 / Lipschitz, many iterations.
Eigen::VectorXd projectedGradient(const Problem& p, double s, double lambda, const Eigen::VectorXd& prev, double l1,
                                  double l2) {
  const Eigen::MatrixXd AtA = p.A.transpose() * p.A;
  const double lipschitz = 2.0 * s * AtA.norm() + 2.0 * lambda + 2.0 * l2;
  Eigen::VectorXd w = Eigen::VectorXd::Constant(p.A.cols(), 0.5);
  for (int it = 0; it < 200000; ++it) {
    const Eigen::VectorXd grad = 2.0 * s * p.A.transpose() * (p.A * w - p.r) + 2.0 * lambda * (w - prev) +
                                 Eigen::VectorXd::Constant(w.size(), l1) + 2.0 * l2 * w;
    w = (w - grad / lipschitz).cwiseMax(0.0).cwiseMin(1.0);
  }
  return w;
}

TEST(GlobalRegularisation, TheRegularisedFitIsTheMinimiserOfTheWrittenOutObjective) {
  const Problem p = makeProblem(3, 3);
  const PoseWeightFit fit(p.rig, p.vertices);
  const double sigma2 = 0.2;
  const double s = 1.0 / (static_cast<double>(p.vertices.size()) * sigma2);
  const Eigen::VectorXd prev = Eigen::VectorXd::Constant(3, 0.3);
  for (const auto& [l1, l2, lambda] : std::vector<std::tuple<double, double, double>>{
           {0.0, 0.0, 0.0}, {0.05, 0.0, 0.0}, {0.0, 0.5, 0.0}, {0.2, 0.3, 0.0}, {0.1, 0.2, 0.4}}) {
    PoseWeightFitOptions o;
    o.sigma2 = sigma2;
    o.l1 = l1;
    o.l2 = l2;
    o.temporal = lambda;
    Eigen::VectorXd w;
    const PoseWeightFitResult res = fit.fit(p.displacement, lambda > 0 ? &prev : nullptr, o, w);
    ASSERT_TRUE(res.stats.converged);
    const Eigen::VectorXd oracle = projectedGradient(p, s, lambda, prev, l1, l2);
    EXPECT_LE((w - oracle).cwiseAbs().maxCoeff(), 1e-6) << "l1 " << l1 << " l2 " << l2 << " lambda " << lambda;
    // KKT of the written-out problem as a box QP: 1/2 w^T H w - g^T w.
    const Eigen::MatrixXd H = 2.0 * s * p.A.transpose() * p.A + 2.0 * (lambda + l2) * Eigen::MatrixXd::Identity(3, 3);
    const Eigen::VectorXd g = 2.0 * s * p.A.transpose() * p.r + 2.0 * lambda * prev - Eigen::VectorXd::Constant(3, l1);
    EXPECT_LE(boundedQpKktViolation(H, g, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3), w),
              1e-9 * (g.cwiseAbs().maxCoeff() + H.diagonal().maxCoeff()));
    EXPECT_NEAR(res.dataCost, s * (p.A * w - p.r).squaredNorm(), 1e-9);
    EXPECT_NEAR(res.regularisationCost, l1 * w.sum() + l2 * w.squaredNorm(), 1e-12);
  }
}

TEST(GlobalRegularisation, ABruteForceGridFindsNothingLowerOnATwoPoseRig) {
  const Problem p = makeProblem(2, 11);
  const PoseWeightFit fit(p.rig, p.vertices);
  PoseWeightFitOptions o;
  o.l1 = 0.3;
  o.l2 = 0.7;
  Eigen::VectorXd w;
  fit.fit(p.displacement, nullptr, o, w);
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(2);
  const double at = objective(p, 1.0, 0.0, none, o.l1, o.l2, w);
  double best = INFINITY;
  Eigen::VectorXd arg(2);
  const int n = 400;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const Eigen::Vector2d x(double(i) / n, double(j) / n);
      const double f = objective(p, 1.0, 0.0, none, o.l1, o.l2, x);
      if (f < best) best = f, arg = x;
    }
  EXPECT_LE(at, best + 1e-12) << "the grid found a lower point than the fit";
  EXPECT_LE((w - arg).cwiseAbs().maxCoeff(), 2.0 / n);
  // The regularisation moved the solution: the plain fit differs.
  Eigen::VectorXd plain;
  fit.fit(p.displacement, nullptr, PoseWeightFitOptions{}, plain);
  EXPECT_GT((plain - w).cwiseAbs().maxCoeff(), 0.01);
}

TEST(GlobalRegularisation, EveryWeightVanishesExactlyAboveTheL1Threshold) {
  const Problem p = makeProblem(3, 5);
  const PoseWeightFit fit(p.rig, p.vertices);
  // At w = 0 the data term's gradient is -2 A^T r: an l1 above its largest entry holds every weight at 0.
  const double threshold = (2.0 * p.A.transpose() * p.r).maxCoeff();
  ASSERT_GT(threshold, 0.0);
  PoseWeightFitOptions o;
  o.l1 = 1.001 * threshold;
  Eigen::VectorXd w;
  fit.fit(p.displacement, nullptr, o, w);
  EXPECT_TRUE((w.array() == 0.0).all()) << w.transpose();
  o.l1 = 0.9 * threshold;
  w.resize(0);
  fit.fit(p.displacement, nullptr, o, w);
  EXPECT_GT(w.maxCoeff(), 0.0);
}

TEST(GlobalRegularisation, OffIgnoresTheWeightsAndBadWeightsAreRefused) {
  const Problem p = makeProblem(3, 5);
  const GlobalSolver solver(p.rig, p.vertices, 0.2);
  GlobalSolveOptions off;
  off.regularisation = GlobalRegularisation::Off;
  off.l1 = 0.5;
  off.l2 = 0.5;
  GlobalSolveOptions plain;
  plain.regularisation = GlobalRegularisation::Manual;
  Eigen::VectorXd a, b;
  double prior = -1.0;
  solver.solveFrame(p.displacement, nullptr, off, a, nullptr, nullptr, &prior);
  solver.solveFrame(p.displacement, nullptr, plain, b);
  EXPECT_TRUE(a.cwiseEqual(b).all());
  EXPECT_EQ(prior, 0.0);
  const PoseWeightFit fit(p.rig, p.vertices);
  PoseWeightFitOptions bad;
  bad.l2 = -1.0;
  EXPECT_THROW(fit.fit(p.displacement, nullptr, bad, a), Error);
  bad.l2 = 0.0;
  bad.l1 = 0.1;
  bad.lower = -1.0;
  EXPECT_NE(test::errorOf([&] { fit.fit(p.displacement, nullptr, bad, a); }).find("bounded below by 0"),
            std::string::npos);
}

// A take of a grid rig with known weights (sparse: each pose on in a third of the frames), seen at a marker lattice
// with Gaussian noise of `noise` (rig units).
struct SyntheticTake {
  Rig rig;
  std::vector<int> vertices;
  std::vector<Eigen::VectorXd> truth;      // per frame: P weights
  std::vector<Eigen::MatrixXd> displaced;  // per frame: #markers by 3 noisy target displacements
};

SyntheticTake makeTake(double noise, int frames) {
  test::GridRigOptions o;
  o.rows = o.cols = 16;
  o.poses = 12;
  o.seed = 4;
  SyntheticTake t;
  t.rig = test::makeGridRig(o);
  t.vertices = test::gridLattice(o, 3);
  test::Rng rng(9);
  for (int f = 0; f < frames; ++f) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(o.poses);
    for (int q = 0; q < o.poses; ++q)
      if (rng.uniform(0.0, 1.0) < 0.33) w[q] = rng.uniform(0.2, 0.8);
    const Eigen::MatrixXd mesh = t.rig.evaluate(w);
    Eigen::MatrixXd d(t.vertices.size(), 3);
    for (size_t m = 0; m < t.vertices.size(); ++m)
      for (int c = 0; c < 3; ++c)
        d(m, c) = mesh(t.vertices[m], c) - t.rig.neutral(t.vertices[m], c) + noise * rng.normal();
    t.truth.push_back(w);
    t.displaced.push_back(d);
  }
  return t;
}

// RMS over frames and vertices of the rig evaluated with weights solved at (l1, l2) against the true mesh.
double denseErrorAgainstTruth(const SyntheticTake& t, double sigma2, double l1, double l2) {
  const GlobalSolver solver(t.rig, t.vertices, sigma2);
  GlobalSolveOptions o;
  o.regularisation = GlobalRegularisation::Manual;
  o.l1 = l1;
  o.l2 = l2;
  double sq = 0.0;
  long n = 0;
  for (size_t f = 0; f < t.truth.size(); ++f) {
    Eigen::VectorXd w;
    solver.solveFrame(t.displaced[f], nullptr, o, w);
    sq += (t.rig.evaluate(w) - t.rig.evaluate(t.truth[f])).squaredNorm();
    n += t.rig.numVertices();
  }
  return std::sqrt(sq / n);
}

TEST(GlobalRegularisation, HeavyNoiseMakesTheCrossValidationRegulariseAndBeatThePlainSolve) {
  const SyntheticTake t = makeTake(0.4, 200);
  const double sigma2 = 0.1;
  GlobalRegularisationOptions o;
  o.threads = 1;
  const GlobalRegularisationResult cv = crossValidateGlobalRegularisation(
      t.rig, t.vertices, sigma2, static_cast<int>(t.truth.size()), [&](int f) { return t.displaced[f]; },
      GlobalSolveOptions{}, o);
  ASSERT_TRUE(cv.crossValidated) << cv.reason;
  EXPECT_EQ(cv.frames, 150);  // capped, evenly spaced
  EXPECT_EQ(cv.folds, 5);
  EXPECT_GT(cv.l1 + cv.l2, 0.0) << "heavy noise, yet no regularisation chosen";
  EXPECT_LT(cv.cvRms, cv.cvRmsOff);
  EXPECT_EQ(cv.cvRmsOff, cv.cvRmsGrid(0, 0));
  EXPECT_EQ(cv.cvRms, cv.cvRmsGrid.minCoeff());
  // Against the truth, on every frame of the take: the chosen regularisation is better than none.
  const double off = denseErrorAgainstTruth(t, sigma2, 0.0, 0.0),
               chosen = denseErrorAgainstTruth(t, sigma2, cv.l1, cv.l2);
  EXPECT_LT(chosen, 0.95 * off) << "off " << off << " chosen " << chosen;
}

TEST(GlobalRegularisation, ExactDataLeavesTheSolveUnregularised) {
  const SyntheticTake t = makeTake(0.0, 60);
  GlobalRegularisationOptions o;
  o.threads = 1;
  const GlobalRegularisationResult cv = crossValidateGlobalRegularisation(
      t.rig, t.vertices, 0.1, static_cast<int>(t.truth.size()), [&](int f) { return t.displaced[f]; },
      GlobalSolveOptions{}, o);
  ASSERT_TRUE(cv.crossValidated);
  EXPECT_EQ(cv.frames, 60);
  EXPECT_EQ(cv.l1, 0.0);
  EXPECT_EQ(cv.l2, 0.0);
  EXPECT_LT(cv.cvRms, 1e-6 * cv.cvRmsDoNothing);
}

TEST(GlobalRegularisation, OneGridPointsErrorRecomputedByHand) {
  const SyntheticTake t = makeTake(0.1, 40);
  const double sigma2 = 0.1;
  GlobalRegularisationOptions o;
  o.threads = 2;
  o.folds = 4;
  const GlobalRegularisationResult cv = crossValidateGlobalRegularisation(
      t.rig, t.vertices, sigma2, static_cast<int>(t.truth.size()), [&](int f) { return t.displaced[f]; },
      GlobalSolveOptions{}, o);
  ASSERT_TRUE(cv.crossValidated);
  const int a = 2, b = 3;
  const int nf = static_cast<int>(t.vertices.size());
  double sq = 0.0, nothing = 0.0;
  long n = 0;
  for (int k = 0; k < 4; ++k) {
    std::vector<int> train, test;
    for (int i = 0; i < nf; ++i) (i % 4 == k ? test : train).push_back(i);
    std::vector<int> trainVertices;
    for (int i : train) trainVertices.push_back(t.vertices[i]);
    const GlobalSolver solver(t.rig, trainVertices, sigma2);
    GlobalSolveOptions go;
    go.regularisation = GlobalRegularisation::Manual;
    go.l1 = cv.l1Grid[a];
    go.l2 = cv.l2Grid[b];
    for (const Eigen::MatrixXd& d : t.displaced) {
      Eigen::MatrixXd dt(train.size(), 3);
      for (size_t j = 0; j < train.size(); ++j) dt.row(j) = d.row(train[j]);
      Eigen::VectorXd w;
      solver.solveFrame(dt, nullptr, go, w);
      const Eigen::MatrixXd mesh = t.rig.evaluate(w);
      for (int i : test) {
        const int v = t.vertices[i];
        sq += (mesh.row(v) - t.rig.neutral.row(v) - d.row(i)).squaredNorm();
        nothing += d.row(i).squaredNorm();
        ++n;
      }
    }
  }
  EXPECT_NEAR(cv.cvRmsGrid(a, b), std::sqrt(sq / n), 1e-9);
  EXPECT_NEAR(cv.cvRmsDoNothing, std::sqrt(nothing / n), 1e-12);
}

TEST(GlobalRegularisation, FrameRunsAreEvenlySpacedCappedAndContiguousWithATemporalTerm) {
  GlobalRegularisationOptions o;
  auto runs = regularisationFrameRuns(100, true, o);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0], std::make_pair(0, 100));
  runs = regularisationFrameRuns(1500, false, o);
  ASSERT_EQ(runs.size(), 150u);
  EXPECT_EQ(runs[0], std::make_pair(5, 1));
  EXPECT_EQ(runs[149], std::make_pair(1495, 1));
  runs = regularisationFrameRuns(1500, true, o);
  ASSERT_EQ(runs.size(), 5u);
  for (const auto& [first, length] : runs) EXPECT_EQ(length, 30);
  EXPECT_EQ(runs[0].first, 135);  // centred in [0, 300)
  EXPECT_EQ(runs[4].first, 1335);
}

// Held-out markers take no part: corrupting them changes nothing the cross-validation sees or chooses.
TEST(GlobalRegularisation, TheRetargeterCrossValidatesOnFeaturesOnlyAndSolvesWithTheChoice) {
  test::GridRigOptions o;
  o.poses = 8;
  auto rig = std::make_shared<const Rig>(test::makeGridRig(o));
  const std::vector<int> markers = test::gridLattice(o, 3);
  Take clean = test::makeGridTake(*rig, markers, 40, 3);
  test::Rng rng(2);
  for (size_t f = 1; f < clean.positions.size(); ++f)
    for (Eigen::Index m = 0; m < clean.positions[f].rows(); ++m)
      for (int c = 0; c < 3; ++c) clean.positions[f](m, c) += 0.2 * rng.normal();
  Take corrupt = clean;
  RetargetSetup setup;
  setup.alignment.stabilize = false;
  setup.threads = 1;
  for (int m = 3; m < static_cast<int>(markers.size()); m += 4) setup.excludedMarkers.push_back(m);
  for (int m : setup.excludedMarkers)
    for (size_t f = 1; f < corrupt.positions.size(); ++f) corrupt.positions[f].row(m) += Eigen::RowVector3d(5, -3, 2);
  Retargeter a(rig, std::make_shared<const Take>(clean), markers, setup);
  Retargeter b(rig, std::make_shared<const Take>(corrupt), markers, setup);
  const GlobalSolveOptions options;  // Auto
  const auto ca = a.globalRegularisation(options), cb = b.globalRegularisation(options);
  ASSERT_TRUE(ca->crossValidated);
  EXPECT_EQ(ca->l1, cb->l1);
  EXPECT_EQ(ca->l2, cb->l2);
  EXPECT_EQ(ca->cvRms, cb->cvRms);
  EXPECT_EQ(a.globalRegularisation(options).get(), ca.get()) << "computed once per temporal term";
  // solve() reports the choice and solves with it: the same as setting it by hand.
  SolveParams p;
  p.solver = SolverKind::Global;
  const TakeSolution autoSolution = a.solve(p);
  ASSERT_TRUE(autoSolution.globalRegularisation);
  EXPECT_EQ(autoSolution.params.global.regularisation, GlobalRegularisation::Auto);
  EXPECT_EQ(autoSolution.params.global.l1, ca->l1);
  EXPECT_EQ(autoSolution.params.global.l2, ca->l2);
  p.global.regularisation = GlobalRegularisation::Manual;
  p.global.l1 = ca->l1;
  p.global.l2 = ca->l2;
  const TakeSolution manual = a.solve(p);
  EXPECT_FALSE(manual.globalRegularisation);
  for (int f = 0; f < a.numFrames(); ++f)
    EXPECT_TRUE(std::get<GlobalFrame>(autoSolution.frames[f])
                    .weights.cwiseEqual(std::get<GlobalFrame>(manual.frames[f]).weights)
                    .all());
  // A cancelled cross-validation stores nothing and throws Cancelled.
  struct Stop : SolveVisitor {
    bool sweep(int, int, double) override { return false; }
  } stop;
  GlobalSolveOptions other;
  other.temporal = 0.1;
  EXPECT_THROW(a.globalRegularisation(other, &stop), Cancelled);
  EXPECT_TRUE(a.globalRegularisation(other)->crossValidated);
}

// The command line: auto by default, off, by hand, a conflict refused; the report states each and the held-out
// do-nothing RMS, which depends on the take and the held-out markers only, not on the solver.
TEST(GlobalRegularisation, TheCommandLineAndTheReportStateTheMode) {
  test::TempDir dir("blendmap-globalreg");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  const std::string take = test::writeTinyTake(dir.str("take.csv"), 30);
  auto run = [&](const std::string& name, const std::string& options) {
    auto r = test::runCli("retarget --rig '" + rig + "' --take '" + take + "' --holdout 4 " + options + " --out '" +
                          dir.str(name) + "'");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    return std::make_pair(r.output, Json::parseFile(dir.str(name) + "/report.json"));
  };
  const auto [autoText, autoReport] = run("auto", "--solver global");
  const Json* g = autoReport.find("global");
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->find("regularisation")->asString(), "auto");
  const Json* cv = g->find("cross_validation");
  ASSERT_NE(cv, nullptr);
  EXPECT_TRUE(cv->find("ran")->asBool());
  EXPECT_LE(cv->find("rms")->asNumber(), cv->find("rms_off")->asNumber());
  EXPECT_EQ(cv->find("rms_grid")->asArray().size(), cv->find("l1_grid")->asArray().size());
  EXPECT_NE(autoText.find("regularisation      auto: l1 = "), std::string::npos) << autoText;
  const auto [offText, offReport] = run("off", "--solver global --global-reg off");
  EXPECT_EQ(offReport.find("global")->find("regularisation")->asString(), "off");
  EXPECT_EQ(offReport.find("global")->find("l1")->asNumber(), 0.0);
  EXPECT_EQ(offReport.find("global")->find("cross_validation"), nullptr);
  const auto [handText, handReport] = run("hand", "--solver global --global-l1 0.01 --global-l2 0.2");
  EXPECT_EQ(handReport.find("global")->find("regularisation")->asString(), "manual");
  EXPECT_EQ(handReport.find("global")->find("l1")->asNumber(), 0.01);
  EXPECT_EQ(handReport.find("global")->find("l2")->asNumber(), 0.2);
  const auto [bpText, bpReport] = run("bp", "--solver bp");
  const double nothing = bpReport.find("metrics")->find("heldout_marker_rms_do_nothing")->asNumber();
  EXPECT_GT(nothing, 0.0);
  for (const Json* r : {&autoReport, &offReport, &handReport})
    EXPECT_EQ(r->find("metrics")->find("heldout_marker_rms_do_nothing")->asNumber(), nothing);
  auto conflict = test::runCli("retarget --rig '" + rig + "' --take '" + take +
                               "' --solver global --global-reg off --global-l1 0.1 --out '" + dir.str("x") + "'");
  EXPECT_EQ(conflict.exitCode, 2) << conflict.output;
  EXPECT_NE(conflict.output.find("by hand"), std::string::npos) << conflict.output;
  auto range = test::runCli("retarget --rig '" + rig + "' --take '" + take +
                            "' --solver global --global-l2 -1 --out '" + dir.str("y") + "'");
  EXPECT_EQ(range.exitCode, 2) << range.output;
}

}  // namespace
}  // namespace blendmap::core
