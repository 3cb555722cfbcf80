#include "core/model/patch_costs.h"

#include <algorithm>
#include <cmath>

#include "core/math/kernels.h"
#include "core/util/error.h"
#include "core/util/parallel_for.h"

namespace blendmap::core {

namespace {
// Copies the upper triangle into the lower one. The scalar QP reads G(a, q) with a < q; the vectorised kernels read
// the same numbers down column a, so they must be exactly equal (Eigen's products are symmetric only up to rounding).
void mirrorUpper(Eigen::MatrixXf& G) {
  for (int q = 0; q < G.cols(); ++q)
    for (int a = 0; a < q; ++a) G(q, a) = G(a, q);
}
}  // namespace

PatchCostModel::PatchCostModel(const Rig& rig, const std::vector<int>& featureVertices, const FeatureGraph& graph,
                               const CostOptions& options, double takeSigma2)
    : options_(options), numPoses_(rig.numPoses()), labels_(rig.numPoses()) {
  const int nf = static_cast<int>(featureVertices.size());
  if (graph.numFeatures() != nf) throw Error("internal: the feature graph and the features disagree");
  D_.resize(nf);
  for (int i = 0; i < nf; ++i) {
    Eigen::MatrixXf D(3, numPoses_);
    for (int p = 0; p < numPoses_; ++p) D.col(p) = rig.deltas[p].row(featureVertices[i]).transpose().cast<float>();
    D_[i] = std::move(D);
  }
  rigSigma2_ = nf > 0 ? rigPoseSigma2(rig.deltas, featureVertices) : 1.0;
  if (!(rigSigma2_ > 0.0))
    throw Error("no pose moves any of the features' vertices; the marker map or the rig is wrong (sigma^2 = 0)");
  const EffectiveScale scale = effectiveScale(options.scale, takeSigma2, rigSigma2_, options.takeFloor);
  usedScale_ = scale.used;
  sigma2_ = scale.sigma2;
  patches_.resize(nf);
  G_.resize(nf);
  diag_.resize(static_cast<size_t>(nf) * numPoses_);
  for (int i = 0; i < nf; ++i) {
    patches_[i] = graph.patch(i);
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(numPoses_, numPoses_);
    for (int j : patches_[i]) G.noalias() += D_[j].cast<double>().transpose() * D_[j].cast<double>();
    G_[i] = G.cast<float>();
    mirrorUpper(G_[i]);
    for (int p = 0; p < numPoses_; ++p) diag_[static_cast<size_t>(i) * numPoses_ + p] = G_[i](p, p);
  }
}

FrameProjection PatchCostModel::project(const Eigen::MatrixXd& displacement) const {
  const int nf = numFeatures();
  FrameProjection out;
  out.b.setZero(numPoses_, nf);
  out.c.assign(nf, 0.0f);
  out.present.assign(nf, 0);
  out.gram.assign(nf, -1);
  std::vector<bool> have(nf);
  for (int j = 0; j < nf; ++j) have[j] = !std::isnan(displacement(j, 0));
  // Per-marker projections D_j^T r_j, shared by every patch that contains marker j.
  Eigen::MatrixXf proj(numPoses_, nf);
  std::vector<float> norm2(nf, 0.0f);
  for (int j = 0; j < nf; ++j) {
    if (!have[j]) continue;
    Eigen::Vector3f r = displacement.row(j).transpose().cast<float>();
    proj.col(j).noalias() = D_[j].transpose() * r;
    norm2[j] = r.squaredNorm();
  }
  for (int i = 0; i < nf; ++i) {
    bool complete = true;
    for (int j : patches_[i]) {
      if (!have[j]) {
        complete = false;
        continue;
      }
      out.b.col(i) += proj.col(j);
      out.c[i] += norm2[j];
      ++out.present[i];
    }
    if (!complete) {
      Eigen::MatrixXf G = Eigen::MatrixXf::Zero(numPoses_, numPoses_);
      for (int j : patches_[i])
        if (have[j]) G.noalias() += D_[j].transpose() * D_[j];
      mirrorUpper(G);
      out.gram[i] = static_cast<int>(out.partialGrams.size());
      out.partialGrams.push_back(std::move(G));
    }
  }
  return out;
}

float PatchCostModel::scale(const FrameProjection& frame, int i) const {
  if (frame.present[i] == 0) return 0.0f;
  return usedScale_ == CostScale::Raw ? 1.0f : static_cast<float>(1.0 / (frame.present[i] * sigma2_));
}

float PatchCostModel::scaleOrClear(const FrameProjection& frame, int i, float* out) const {
  const float s = scale(frame, i);
  if (s == 0.0f) std::fill(out, out + labels_.size(), 0.0f);
  return s;
}

void PatchCostModel::unaryFeature(const FrameProjection& frame, int i, float* out) const {
  const float s = scaleOrClear(frame, i, out);
  if (s == 0.0f) return;
  const Eigen::MatrixXf& G = gramOf(frame, i);
  const float* diag = diag_.data() + static_cast<size_t>(i) * numPoses_;
  float partialDiag[kMaxStackPoses];
  std::vector<float> bigDiag;
  if (frame.gram[i] >= 0) {
    float* d = numPoses_ <= kMaxStackPoses ? partialDiag : (bigDiag.resize(numPoses_), bigDiag.data());
    for (int p = 0; p < numPoses_; ++p) d[p] = G(p, p);
    diag = d;
  }
  simd::kernels().pairCosts(G.data(), diag, frame.b.col(i).data(), frame.c[i], s, numPoses_,
                            options_.domain == WeightDomain::Simplex, out);
}

void PatchCostModel::unaryFeatureReference(const FrameProjection& frame, int i, float* out) const {
  const float s = scaleOrClear(frame, i, out);
  if (s == 0.0f) return;
  const Eigen::MatrixXf& G = gramOf(frame, i);
  const float* b = frame.b.col(i).data();
  const float c = frame.c[i];
  int l = 0;
  for (int a = 0; a < numPoses_; ++a) {
    const float gaa = G(a, a), ba = b[a];
    for (int q = a + 1; q < numPoses_; ++q, ++l)
      out[l] = s * fitPosePair<float>(gaa, G(a, q), G(q, q), ba, b[q], c, options_.domain).cost;
  }
}

void PatchCostModel::unary(const FrameProjection& frame, float* out, int threads) const {
  const size_t L = static_cast<size_t>(labels_.size());
  const int nf = numFeatures();
  // At least 64 features a thread: below that, starting threads costs more than the features.
  threads = std::clamp(threads, 1, std::max(1, nf / 64));
  parallelFor(nf, threads, [&](int i) { unaryFeature(frame, i, out + i * L); });
}

PairFit<float> PatchCostModel::fit(const FrameProjection& frame, int feature, int label) const {
  requireValidLabel(labels_, label, feature, -1);
  const float s = scale(frame, feature);
  if (s == 0.0f) return {0.0f, 0.0f, 0.0f};
  const Eigen::MatrixXf& G = gramOf(frame, feature);
  const int a = labels_.poseA(label), q = labels_.poseB(label);
  const float* b = frame.b.col(feature).data();
  PairFit<float> f = fitPosePair<float>(G(a, a), G(a, q), G(q, q), b[a], b[q], frame.c[feature], options_.domain);
  f.cost *= s;
  return f;
}

size_t PatchCostModel::memoryBytes() const {
  size_t bytes = 0;
  for (const auto& g : G_) bytes += static_cast<size_t>(g.size()) * sizeof(float);
  for (const auto& d : D_) bytes += static_cast<size_t>(d.size()) * sizeof(float);
  return bytes + diag_.size() * sizeof(float);
}

}  // namespace blendmap::core
