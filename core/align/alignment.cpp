#include "core/align/alignment.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "core/align/pose_weight_fit.h"
#include "core/util/error.h"

namespace blendmap::core {

void fitSimilarity(const Eigen::MatrixXd& src, const Eigen::MatrixXd& dst, Eigen::Matrix3d& R, Eigen::Vector3d& t,
                   double& scale) {
  Eigen::Matrix4d T = Eigen::umeyama(src.transpose(), dst.transpose(), true);
  Eigen::Matrix3d sR = T.topLeftCorner<3, 3>();
  scale = std::cbrt(sR.determinant());
  R = sR / scale;
  t = T.topRightCorner<3, 1>();
}

Eigen::Isometry3d fitRigid(const Eigen::MatrixXd& src, const Eigen::MatrixXd& dst) {
  Eigen::Matrix4d T = Eigen::umeyama(src.transpose(), dst.transpose(), false);
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.matrix() = T;
  return iso;
}

namespace {
Eigen::MatrixXd gatherRows(const Eigen::MatrixXd& M, const std::vector<int>& rows) {
  Eigen::MatrixXd out(rows.size(), 3);
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = M.row(rows[i]);
  return out;
}

// Rigid fit with one round of outlier rejection: a stable marker that the actor moved (a raised brow) must not
// drag the head pose. Residuals below `floor` are never outliers, and a rejection that would leave a degenerate
// (collinear) set is not taken.
Eigen::Isometry3d robustRigid(const Eigen::MatrixXd& src, const Eigen::MatrixXd& dst, double outlierFactor,
                              double floor, double& rms) {
  Eigen::Isometry3d T = fitRigid(src, dst);
  auto residuals = [&](const Eigen::Isometry3d& X) -> Eigen::VectorXd {
    return ((src * X.linear().transpose()).rowwise() + X.translation().transpose() - dst).rowwise().norm();
  };
  Eigen::VectorXd res = residuals(T);
  if (src.rows() > 4 && outlierFactor > 0) {
    std::vector<double> sorted(res.data(), res.data() + res.size());
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = std::max(outlierFactor * sorted[sorted.size() / 2], floor);
    std::vector<int> keep;
    for (int i = 0; i < res.size(); ++i)
      if (res[i] <= limit) keep.push_back(i);
    if (keep.size() >= 3 && keep.size() < static_cast<size_t>(res.size())) {
      const Eigen::MatrixXd s = gatherRows(src, keep);
      if (pointSpread(s) > 0.05) {
        T = fitRigid(s, gatherRows(dst, keep));
        res = residuals(T);
      }
    }
  }
  rms = std::sqrt(res.squaredNorm() / std::max<Eigen::Index>(1, res.size()));
  return T;
}
// Alternating head pose / expression fit on the markers of one frame (AlignmentOptions::expressionRounds): the
// expression is the global weight fit (pose_weight_fit.h, the global solver's) on the compensation markers.
class ExpressionCompensation {
 public:
  ExpressionCompensation(const Rig& rig, const std::vector<int>& markerVertices, const std::vector<bool>& excluded,
                         const Eigen::MatrixXd& reference, const AlignmentOptions& options, double floor)
      : options_(options), floor_(floor) {
    if (options.expressionRounds <= 0 || rig.numPoses() == 0) return;
    std::vector<int> all;
    for (int m = 0; m < static_cast<int>(markerVertices.size()); ++m)
      if (!excluded[m]) all.push_back(m);
    const size_t cap = static_cast<size_t>(std::max(4, options.expressionMaxMarkers));
    const double stride = all.size() > cap ? static_cast<double>(all.size()) / static_cast<double>(cap) : 1.0;
    for (double k = 0; k < static_cast<double>(all.size()); k += stride) markers_.push_back(all[size_t(k)]);
    std::vector<int> vertices;
    base_.resize(static_cast<Eigen::Index>(markers_.size()), 3);
    for (size_t k = 0; k < markers_.size(); ++k) {
      const int m = markers_[k], v = markerVertices[m];
      vertices.push_back(v);
      // Where the marker sits with no expression: the displacement reference (rig vertex or aligned neutral frame).
      base_.row(static_cast<Eigen::Index>(k)) = options.reference == DisplacementReference::RigNeutral
                                                    ? Eigen::RowVector3d(rig.neutral.row(v))
                                                    : Eigen::RowVector3d(reference.row(m));
    }
    fit_.emplace(rig, vertices);
    w_ = Eigen::VectorXd::Zero(rig.numPoses());
  }

  bool active() const { return markers_.size() >= 4; }

  // The rigid transform that takes the frame's stabilised markers `A` (#M by 3, rig space) closer to the expression
  // fitted to them; `rms` receives the residual after the last round.
  Eigen::Isometry3d refine(int f, const Take& take, const Eigen::MatrixXd& A, double& rms) {
    std::vector<int> use;  // indices into markers_
    for (size_t k = 0; k < markers_.size(); ++k)
      if (take.present(f, markers_[k])) use.push_back(static_cast<int>(k));
    Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
    rms = 0.0;
    if (use.size() < 4) return S;
    Eigen::MatrixXd X(use.size(), 3), Y(use.size(), 3);
    for (size_t i = 0; i < use.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = A.row(markers_[use[i]]);
    // Target displacements of all compensation markers, NaN where the marker is missing in this frame.
    Eigen::MatrixXd R = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(markers_.size()), 3, std::nan(""));
    for (int round = 0; round < options_.expressionRounds; ++round) {
      const Eigen::MatrixXd Xs = (X * S.linear().transpose()).rowwise() + S.translation().transpose();
      for (size_t i = 0; i < use.size(); ++i) R.row(use[i]) = Xs.row(static_cast<Eigen::Index>(i)) - base_.row(use[i]);
      fit_->fit(R, nullptr, PoseWeightFitOptions{}, w_);  // warm-started from the previous frame
      for (size_t i = 0; i < use.size(); ++i) {
        const auto k = static_cast<Eigen::Index>(use[i]);
        Y.row(static_cast<Eigen::Index>(i)) = base_.row(k) + (fit_->basis(use[i]) * w_).transpose();
      }
      S = robustRigid(X, Y, options_.outlierFactor, floor_, rms);
    }
    return S;
  }

 private:
  const AlignmentOptions& options_;
  double floor_;
  std::vector<int> markers_;          ///< take markers taking part
  Eigen::MatrixXd base_;              ///< per such marker: its position with no expression (rig space)
  std::optional<PoseWeightFit> fit_;  ///< the weight fit on their vertices (when active)
  Eigen::VectorXd w_;                 ///< the last frame's weights: the warm start
};

}  // namespace

Alignment alignTake(const Take& take, const Rig& rig, const std::vector<int>& markerVertices,
                    const AlignmentOptions& options) {
  const int nm = take.numMarkers();
  const int nf = take.numFrames();
  Alignment out;
  auto frameIndex = [&](int number) {
    auto it = std::find(take.frameNumbers.begin(), take.frameNumbers.end(), number);
    if (it == take.frameNumbers.end())
      throw Error(take.source + ": there is no frame " + std::to_string(number) +
                  " for --neutral-frame(s) (the take has frames " + std::to_string(take.frameNumbers.front()) + ".." +
                  std::to_string(take.frameNumbers.back()) + ")");
    return static_cast<int>(it - take.frameNumbers.begin());
  };
  if (options.neutralFrame >= 0) out.neutralFrameIndex = frameIndex(options.neutralFrame);
  int lastNeutral = out.neutralFrameIndex;
  if (options.neutralFrameLast >= 0) {
    lastNeutral = frameIndex(options.neutralFrameLast);
    if (lastNeutral < out.neutralFrameIndex)
      throw Error(take.source + ": the neutral window " + std::to_string(take.frameNumbers[out.neutralFrameIndex]) +
                  "-" + std::to_string(options.neutralFrameLast) + " ends before it starts (--neutral-frames A-B)");
  }
  out.neutralFrameCount = lastNeutral - out.neutralFrameIndex + 1;
  const int f0 = out.neutralFrameIndex;
  const int f0number = take.frameNumbers[f0];
  // The neutral reference in take space: the frame itself, or the window's median.
  const Eigen::MatrixXd neutral = neutralReference(take, f0, lastNeutral);
  auto presentNeutral = [&](int m) { return !std::isnan(neutral(m, 0)); };

  // 1. Similarity on the neutral frame.
  std::vector<bool> excluded(nm, false);
  for (int m : options.excluded)
    if (m >= 0 && m < nm) excluded[m] = true;
  std::vector<int> present0;
  for (int m = 0; m < nm; ++m)
    if (presentNeutral(m) && !excluded[m]) present0.push_back(m);
  if (present0.size() < 3)
    throw Error(take.source + ": the neutral frame " + std::to_string(f0number) + " has only " +
                std::to_string(present0.size()) +
                " markers present; alignment needs at least three (choose another --neutral-frame)");
  Eigen::MatrixXd src = gatherRows(neutral, present0);
  Eigen::MatrixXd dst(present0.size(), 3);
  for (size_t i = 0; i < present0.size(); ++i)
    dst.row(static_cast<Eigen::Index>(i)) = rig.neutral.row(markerVertices[present0[i]]);
  {
    Eigen::MatrixXd centred = src.rowwise() - src.colwise().mean();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
    const auto s = svd.singularValues();
    if (s.size() < 2 || s[1] < 1e-9 * std::max(1.0, s[0]))
      throw Error(take.source + ": the markers of the neutral frame " + std::to_string(f0number) +
                  " are (nearly) collinear; alignment needs markers spread over the face");
  }
  fitSimilarity(src, dst, out.rotation, out.translation, out.scale);
  if (!(out.scale > 0) || !std::isfinite(out.scale))
    throw Error(take.source + ": cannot align the neutral frame to the rig (degenerate scale); check the marker map");
  auto toRig = [&](const Eigen::MatrixXd& P) -> Eigen::MatrixXd {
    return ((out.scale * P * out.rotation.transpose()).rowwise() + out.translation.transpose());
  };
  {
    Eigen::MatrixXd mapped = toRig(src);
    out.neutralRms = std::sqrt((mapped - dst).squaredNorm() / static_cast<double>(src.rows()));
  }

  // Reference positions of each marker in rig space: the aligned neutral frame where present, else the rig vertex.
  Eigen::MatrixXd reference(nm, 3);
  {
    Eigen::MatrixXd a0 = toRig(neutral);
    for (int m = 0; m < nm; ++m)
      reference.row(m) =
          presentNeutral(m) ? Eigen::RowVector3d(a0.row(m)) : Eigen::RowVector3d(rig.neutral.row(markerVertices[m]));
  }

  // 3a. What the displacements are measured from.
  AlignmentOptions resolved = options;
  if (options.reference == DisplacementReference::Auto) {
    out.displacementDecision = decideDisplacement(out.neutralRms, out.scale * markerNoiseLevel(take), rig.diagonal(),
                                                  options.displacementDecision);
    out.reference =
        out.displacementDecision.takeNeutral ? DisplacementReference::NeutralFrame : DisplacementReference::RigNeutral;
  } else {
    out.reference = options.reference;
    out.displacementDecision.takeNeutral = options.reference == DisplacementReference::NeutralFrame;
    out.displacementDecision.reason =
        std::string("from the ") + (out.displacementDecision.takeNeutral ? "take's" : "rig's") +
        " neutral, as asked (--displacement " + kDisplacementReferenceNames.str(options.reference) + ")";
  }
  resolved.reference = out.reference;

  // 2. Stable markers.
  if (!options.stableMarkers.empty()) {
    for (const auto& name : options.stableMarkers) {
      int m = take.markerIndex(name);
      if (m < 0) throw Error(take.source + ": the stable marker '" + name + "' (--stable) is not in the take");
      out.stableMarkers.push_back(m);
    }
    if (out.stableMarkers.size() < 3) throw Error("--stable needs at least three markers for a rigid fit");
  } else {
    out.stableChoice = chooseStableMarkers(take, rig, markerVertices, excluded, out.scale, options.stable);
    out.stableMarkers = out.stableChoice.markers;
  }

  // 3. Per-frame rigid stabilisation and displacements.
  out.aligned.resize(nf);
  out.displacement.resize(nf);
  out.headMotion.assign(nf, Eigen::Isometry3d::Identity());
  out.stableRms.assign(nf, 0.0);
  Eigen::Isometry3d previous = Eigen::Isometry3d::Identity();
  // Residuals this small are measurement noise, not a moved marker.
  const double floor = 1e-3 * rig.diagonal();
  ExpressionCompensation compensation(rig, markerVertices, excluded, reference, resolved, floor);
  if (compensation.active()) out.compensatedRms.assign(nf, 0.0);
  for (int f = 0; f < nf; ++f) {
    Eigen::MatrixXd A = toRig(take.positions[f]);  // NaN rows stay NaN
    if (options.stabilize) {
      std::vector<int> use;
      for (int m : out.stableMarkers)
        if (take.present(f, m)) use.push_back(m);
      Eigen::Isometry3d T = previous;
      if (use.size() >= 3) {
        double rms = 0;
        T = robustRigid(gatherRows(A, use), gatherRows(reference, use), options.outlierFactor, floor, rms);
        out.stableRms[f] = rms;
      } else {
        ++out.framesWithoutStableFit;
      }
      previous = T;
      out.headMotion[f] = T.inverse();
      A = (A * T.linear().transpose()).rowwise() + T.translation().transpose();
    }
    if (options.stabilize && compensation.active()) {
      const Eigen::Isometry3d S = compensation.refine(f, take, A, out.compensatedRms[f]);
      out.headMotion[f] = out.headMotion[f] * S.inverse();
      A = (A * S.linear().transpose()).rowwise() + S.translation().transpose();
    }
    Eigen::MatrixXd D(nm, 3);
    for (int m = 0; m < nm; ++m) {
      const Eigen::RowVector3d base = out.reference == DisplacementReference::RigNeutral
                                          ? Eigen::RowVector3d(rig.neutral.row(markerVertices[m]))
                                          : Eigen::RowVector3d(reference.row(m));
      D.row(m) = A.row(m) - base;  // NaN propagates for missing samples
    }
    out.aligned[f] = std::move(A);
    out.displacement[f] = std::move(D);
  }
  return out;
}

}  // namespace blendmap::core
