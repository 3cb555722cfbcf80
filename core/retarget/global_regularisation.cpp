#include "core/retarget/global_regularisation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "core/align/pose_weight_fit.h"
#include "core/util/error.h"
#include "core/util/parallel_for.h"

namespace blendmap::core {

namespace {

void checkGrid(const std::vector<double>& grid, const char* name) {
  if (grid.empty() || grid.front() != 0.0)
    throw Error(std::string("the global regularisation's ") + name + " grid must start at 0");
  for (size_t i = 1; i < grid.size(); ++i)
    if (!(grid[i] > grid[i - 1]) || !std::isfinite(grid[i]))
      throw Error(std::string("the global regularisation's ") + name + " grid must be finite and ascending");
}

// s1: the median over frames of the smallest l1 that zeroes every weight of the frame (no temporal term).
double l1Scale(const PoseWeightFit& all, const std::vector<Eigen::MatrixXd>& frames, double sigma2) {
  std::vector<double> values;
  for (const Eigen::MatrixXd& d : frames) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(all.numPoses());
    int present = 0;
    for (int m = 0; m < all.numMarkers(); ++m) {
      if (std::isnan(d(m, 0))) continue;
      g.noalias() += all.basis(m).transpose() * d.row(m).transpose();
      ++present;
    }
    if (present > 0 && all.numPoses() > 0) values.push_back(std::max(0.0, 2.0 * g.maxCoeff() / (present * sigma2)));
  }
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// What one fold contributes to every grid point: squared prediction errors and their count.
struct FoldSums {
  std::vector<double> sq;
  long count = 0;
  double nothingSq = 0.0;
};

}  // namespace

std::vector<std::pair<int, int>> regularisationFrameRuns(int numFrames, bool temporal,
                                                         const GlobalRegularisationOptions& options) {
  std::vector<std::pair<int, int>> runs;
  if (numFrames <= 0) return runs;
  if (numFrames <= options.maxFrames) return {{0, numFrames}};
  const int length = temporal ? std::clamp(options.chunkFrames, 1, options.maxFrames) : 1;
  const int count = std::max(1, options.maxFrames / length);
  for (int c = 0; c < count; ++c) {
    // Centred in each of `count` equal spans of the take.
    const double centre = (c + 0.5) * numFrames / count;
    const int first = std::clamp(static_cast<int>(std::floor(centre - 0.5 * length + 0.5)), 0, numFrames - length);
    if (!runs.empty() && first < runs.back().first + runs.back().second) continue;  // never overlap
    runs.push_back({first, length});
  }
  return runs;
}

GlobalRegularisationResult crossValidateGlobalRegularisation(
    const Rig& rig, const std::vector<int>& featureVertices, double sigma2, int numFrames,
    const std::function<Eigen::MatrixXd(int)>& featureDisplacement, const GlobalSolveOptions& solve,
    const GlobalRegularisationOptions& options, SolveVisitor* visitor) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.folds < 2) throw Error("the global regularisation needs at least 2 folds");
  if (options.maxFrames < 1) throw Error("the global regularisation needs at least 1 frame");
  if (!(sigma2 > 0.0)) throw Error("internal: the global regularisation needs sigma^2 > 0");
  checkGrid(options.l1Factors, "l1");
  checkGrid(options.l2Factors, "l2");
  GlobalRegularisationResult out;
  const int nf = static_cast<int>(featureVertices.size());
  const int folds = std::min(options.folds, nf);
  if (nf < 3 || folds < 2) {
    out.reason = "too few features to cross-validate (" + std::to_string(nf) + ")";
    return out;
  }
  if (numFrames < 1) {
    out.reason = "no frames";
    return out;
  }
  const bool temporal = solve.temporal > 0.0;
  const std::vector<std::pair<int, int>> runs = regularisationFrameRuns(numFrames, temporal, options);
  std::vector<Eigen::MatrixXd> frames;
  for (const auto& [first, length] : runs)
    for (int f = first; f < first + length; ++f) {
      frames.push_back(featureDisplacement(f));
      if (frames.back().rows() != nf) throw Error("internal: regularisation frame with the wrong number of features");
    }
  const int ns = static_cast<int>(frames.size());

  // The take-relative scales of the grid.
  const PoseWeightFit all(rig, featureVertices);
  double trace = 0.0;
  for (int m = 0; m < nf; ++m) trace += all.basis(m).squaredNorm();
  out.l2Scale = rig.numPoses() > 0 ? trace / (rig.numPoses() * nf * sigma2) : 0.0;
  out.l1Scale = l1Scale(all, frames, sigma2);
  if (!(out.l1Scale > 0.0)) out.l1Scale = out.l2Scale;  // a take without motion: any scale will do
  if (!(out.l2Scale > 0.0)) {
    out.reason = "the rig's poses move none of the features";
    return out;
  }
  for (double f : options.l1Factors) out.l1Grid.push_back(f * out.l1Scale);
  for (double f : options.l2Factors) out.l2Grid.push_back(f * out.l2Scale);
  const int n1 = static_cast<int>(out.l1Grid.size()), n2 = static_cast<int>(out.l2Grid.size());
  const int points = n1 * n2;

  std::vector<FoldSums> sums(folds);
  std::atomic<bool> cancelled{false};
  parallelFor(folds, resolveThreads(options.threads, folds), [&](int k, int thread) {
    std::vector<int> train, test, testIndex;
    for (int i = 0; i < nf; ++i) {
      if (i % folds == k) {
        test.push_back(featureVertices[i]);
        testIndex.push_back(i);
      } else {
        train.push_back(i);
      }
    }
    std::vector<int> trainVertices;
    for (int i : train) trainVertices.push_back(featureVertices[i]);
    const GlobalSolver solver(rig, trainVertices, sigma2);
    const PoseWeightFit predict(rig, test);
    std::vector<Eigen::MatrixXd> trainD(ns), testD(ns);
    for (int s = 0; s < ns; ++s) {
      trainD[s].resize(static_cast<Eigen::Index>(train.size()), 3);
      for (size_t j = 0; j < train.size(); ++j) trainD[s].row(j) = frames[s].row(train[j]);
      testD[s].resize(static_cast<Eigen::Index>(test.size()), 3);
      for (size_t j = 0; j < test.size(); ++j) testD[s].row(j) = frames[s].row(testIndex[j]);
    }
    FoldSums& fs = sums[k];
    fs.sq.assign(points, 0.0);
    for (int s = 0; s < ns; ++s)
      for (Eigen::Index j = 0; j < testD[s].rows(); ++j)
        if (!std::isnan(testD[s](j, 0))) {
          fs.nothingSq += testD[s].row(j).squaredNorm();
          ++fs.count;
        }
    // Each frame's solution at the previous grid point is the next one's warm start (nearby problems).
    std::vector<Eigen::VectorXd> warm(ns);
    GlobalSolveOptions o = solve;
    o.regularisation = GlobalRegularisation::Manual;
    for (int a = 0; a < n1 && !cancelled; ++a)
      for (int b = 0; b < n2 && !cancelled; ++b) {
        o.l1 = out.l1Grid[a];
        o.l2 = out.l2Grid[b];
        double sq = 0.0;
        int s = 0;
        for (const auto& run : runs)
          for (int t = 0; t < run.second; ++t, ++s) {
            const Eigen::VectorXd* previous = t > 0 ? &warm[s - 1] : nullptr;
            solver.solveFrame(trainD[s], previous, o, warm[s]);
            for (Eigen::Index j = 0; j < testD[s].rows(); ++j)
              if (!std::isnan(testD[s](j, 0)))
                sq += (predict.basis(static_cast<int>(j)) * warm[s] - testD[s].row(j).transpose()).squaredNorm();
          }
        fs.sq[a * n2 + b] = sq;
        if (thread == 0 && visitor && !visitor->sweep(-1, a * n2 + b, 0.0)) cancelled = true;
      }
    return !cancelled.load();
  });
  if (cancelled) throw Cancelled();

  long count = 0;
  double nothingSq = 0.0;
  std::vector<double> sq(points, 0.0);
  for (const FoldSums& fs : sums) {
    count += fs.count;
    nothingSq += fs.nothingSq;
    for (int p = 0; p < points; ++p) sq[p] += fs.sq[p];
  }
  out.folds = folds;
  out.frames = ns;
  if (count == 0) {
    out.reason = "no fold marker is present in the sampled frames";
    return out;
  }
  out.crossValidated = true;
  out.cvRmsGrid.resize(n1, n2);
  for (int a = 0; a < n1; ++a)
    for (int b = 0; b < n2; ++b) out.cvRmsGrid(a, b) = std::sqrt(sq[a * n2 + b] / count);
  out.cvRmsOff = out.cvRmsGrid(0, 0);
  out.cvRmsDoNothing = std::sqrt(nothingSq / count);
  // Lowest error; among equal ones the smallest regularisation: grid points in order of a + b, then a.
  int bestA = 0, bestB = 0;
  for (int sum = 1; sum <= n1 + n2 - 2; ++sum)
    for (int a = std::max(0, sum - (n2 - 1)); a <= std::min(sum, n1 - 1); ++a) {
      const int b = sum - a;
      if (out.cvRmsGrid(a, b) < out.cvRmsGrid(bestA, bestB) * (1.0 - 1e-12)) bestA = a, bestB = b;
    }
  out.l1 = out.l1Grid[bestA];
  out.l2 = out.l2Grid[bestB];
  out.cvRms = out.cvRmsGrid(bestA, bestB);
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace blendmap::core
