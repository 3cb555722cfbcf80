#include "core/demo/head_mesher.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "core/demo/falloff.h"

namespace blendmap::core::demo {

namespace {

using Vec3 = Eigen::Vector3d;

/// n+1 values from a to b such that `density` integrates to the same amount between neighbours.
std::vector<double> sampleByDensity(double a, double b, int n, const std::function<double(double)>& density) {
  const int steps = 8192;
  std::vector<double> cumulative(steps + 1, 0.0);
  const double h = (b - a) / steps;
  for (int k = 0; k < steps; ++k) cumulative[k + 1] = cumulative[k] + h * density(a + (k + 0.5) * h);
  std::vector<double> out(n + 1);
  out[0] = a;
  out[n] = b;
  int k = 0;
  for (int m = 1; m < n; ++m) {
    const double target = cumulative[steps] * m / n;
    while (k < steps - 1 && cumulative[k + 1] < target) ++k;
    const double span = cumulative[k + 1] - cumulative[k];
    out[m] = a + h * (k + (span > 0.0 ? (target - cumulative[k]) / span : 0.0));
  }
  return out;
}

/// Neutral lid profiles: how far (cm) each lid margin sits from the slit at position u across the eye.
double upperProfile(double u) {
  if (std::abs(u) >= 1.0) return 0.0;
  return std::pow(1.0 - u * u, 0.75) * (1.0 - 0.12 * u);  // peak a little towards the nose
}
double lowerProfile(double u) {
  if (std::abs(u) >= 1.0) return 0.0;
  return std::pow(1.0 - u * u, 0.85) * (1.0 + 0.15 * u);  // lowest point a little towards the temple
}

}  // namespace

HeadMesh::HeadMesh(const HeadMeshOptions& o) : opt_(o) {
  cols_ = std::max(48, o.skinColumns + (o.skinColumns & 1));
  rings_ = std::max(40, o.skinRings);
  makeGrid();
  makeSkinTopology();
  rawSkin_ = skinPositions(LidState{}, LidState{});
  neutral_ = rawSkin_;
  normals_ = Eigen::MatrixXd::Zero(skinCount_, 3);
  for (int v = 0; v < skinCount_; ++v) normals_.row(v) = headNormal(L_, neutral_.row(v).transpose()).transpose();

  // Landmarks of the left half (the mouth corner vertex and the middle of the lip line).
  mouthCorner_ = neutral_.row(skinIndex(mouthCornerCol_, mouthRow_)).transpose();
  lipCentre_ = neutral_.row(skinIndex(cols_ / 2, mouthRow_)).transpose();

  if (opt_.eyeballs) addEyeballs();
  if (opt_.mouthInterior) {
    addTeeth();
    addMouthBag();
  }
  {
    Eigen::MatrixXd grown = Eigen::MatrixXd::Zero(neutral_.rows(), 3);
    grown.topRows(skinCount_) = normals_;
    normals_ = grown;
  }
  // Exact mirror symmetry of the neutral.
  {
    const Eigen::MatrixXd d = symmetrised(neutral_);
    neutral_ = d;
  }
}

void HeadMesh::makeGrid() {
  // Columns: mirror pairs around theta = 0 (front) with theta = +-pi (back) shared.
  const int half = cols_ / 2;
  const double faceHalfWidth = 55.0 * kPi / 180.0;
  auto columnDensity = [&](double t) {
    return 0.3 + 0.7 * (1.0 - smoothstep(faceHalfWidth - 0.2, faceHalfWidth + 0.2, t));
  };
  const std::vector<double> halfTheta = sampleByDensity(0.0, kPi, half, columnDensity);
  theta_.assign(cols_, 0.0);
  for (int k = 0; k <= half; ++k) {
    theta_[(half + k) % cols_] = halfTheta[k];
    theta_[half - k] = -halfTheta[k];
  }
  theta_[0] = -kPi;
  // Rows: dense from below the chin to the top of the forehead, densest across the lips and the eyes.
  auto elevation = [&](const Vec3& p) {
    const Vec3 d = p - L_.rayOrigin;
    return std::atan2(d.y(), std::hypot(d.x(), d.z()));
  };
  const double mouthElevation = elevation(L_.lipSeam);
  const Vec3 pupilGuess = L_.eyeCentre + Vec3(0, 0, L_.eyeRadius) - L_.rayOrigin;
  const double eyeElevation = std::atan2(pupilGuess.y(), std::hypot(pupilGuess.x(), pupilGuess.z()));
  auto rowDensity = [&](double p) {
    const double lo = elevation({0.0, -11.5, 5.5}), hi = elevation({0.0, 8.0, 7.5});  // under the chin, forehead
    return 0.3 + 0.7 * smoothstep(lo - 0.15, lo + 0.1, p) * (1.0 - smoothstep(hi - 0.1, hi + 0.15, p)) +
           1.0 * kernel((p - mouthElevation) / 0.14) + 0.7 * kernel((p - eyeElevation) / 0.12);
  };
  const std::vector<double> rows = sampleByDensity(-kPi / 2, kPi / 2, rings_ + 1, rowDensity);
  phi_.assign(rows.begin() + 1, rows.end() - 1);

  // Snap the mouth and the eyes to grid lines.
  auto nearestRow = [&](double phi) {
    int best = 0;
    for (int j = 1; j < rings_; ++j)
      if (std::abs(phi_[j] - phi) < std::abs(phi_[best] - phi)) best = j;
    return best;
  };
  auto nearestCol = [&](double theta) {
    int best = 0;
    for (int i = 1; i < cols_; ++i)
      if (std::abs(theta_[i] - theta) < std::abs(theta_[best] - theta)) best = i;
    return best;
  };
  mouthRow_ = nearestRow(mouthElevation);
  mouthPhi_ = phi_[mouthRow_];
  {
    const Vec3 seamDir = headRayDirection(0.0, mouthPhi_);
    mouthRadius_ = headRayHit(L_, seamDir);
    const Vec3 seam = L_.rayOrigin + mouthRadius_ * seamDir;
    mouthCornerCol_ = nearestCol(std::atan2(L_.mouthCornerX, seam.z() - 1.0 - L_.rayOrigin.z()));
    mouthCornerTheta_ = theta_[mouthCornerCol_];
  }
  // Eye: put the pupil on a grid row, then move the eyeball so its pupil is exactly on that row.
  {
    const Vec3& c = L_.rayOrigin;
    Vec3 pupil = L_.eyeCentre + Vec3(0, 0, L_.eyeRadius);
    const double horiz = std::hypot(pupil.x() - c.x(), pupil.z() - c.z());
    eyeL_.row = nearestRow(std::atan2(pupil.y() - c.y(), horiz));
    pupil.y() = c.y() + horiz * std::tan(phi_[eyeL_.row]);
    L_.eyeCentre.y() = pupil.y();
    eyeL_.radius = (pupil - c).norm();
    eyeL_.innerCol = nearestCol(std::atan2(L_.eyeCentre.x() - 1.3, pupil.z() - 0.45 - c.z()));
    eyeL_.outerCol = nearestCol(std::atan2(L_.eyeCentre.x() + 1.3, pupil.z() - 0.9 - c.z()));
    eyeL_.thetaInner = theta_[eyeL_.innerCol];
    eyeL_.thetaOuter = theta_[eyeL_.outerCol];
    eyeR_ = eyeL_;
    eyeR_.innerCol = mirrorCol(eyeL_.innerCol);
    eyeR_.outerCol = mirrorCol(eyeL_.outerCol);
    eyeR_.thetaInner = -eyeL_.thetaInner;
    eyeR_.thetaOuter = -eyeL_.thetaOuter;
  }
}

void HeadMesh::makeSkinTopology() {
  info_.clear();
  for (int j = 0; j < rings_; ++j)
    for (int i = 0; i < cols_; ++i) {
      HeadVertex vi;
      vi.row = j;
      vi.col = i;
      vi.theta = theta_[i];
      vi.phi = phi_[j];
      vi.mirror = skinIndex(mirrorCol(i), j);
      info_.push_back(vi);
    }
  const int bottom = static_cast<int>(info_.size());
  {
    HeadVertex vi;
    vi.phi = -kPi / 2;
    vi.mirror = bottom;
    info_.push_back(vi);
    vi.phi = kPi / 2;
    vi.mirror = bottom + 1;
    info_.push_back(vi);
  }
  const int top = bottom + 1;

  // Duplicate the interior vertices of the three slits; the lower side of each slit uses the copies.
  auto makeSlit = [&](int row, int colA, int colB, std::vector<int>& dup) {
    dup.assign(cols_, -1);
    for (int i = std::min(colA, colB) + 1; i < std::max(colA, colB); ++i) {
      HeadVertex vi = info_[skinIndex(i, row)];
      vi.lowerCopy = true;
      dup[i] = static_cast<int>(info_.size());
      info_.push_back(vi);
    }
  };
  makeSlit(mouthRow_, mirrorCol(mouthCornerCol_), mouthCornerCol_, mouthDup_);
  makeSlit(eyeL_.row, eyeL_.innerCol, eyeL_.outerCol, eyeLDup_);
  makeSlit(eyeR_.row, eyeR_.innerCol, eyeR_.outerCol, eyeRDup_);
  // Mirror links of the copies (after all exist, since the mouth's mirror is itself and the eyes swap).
  for (int i = 0; i < cols_; ++i) {
    if (mouthDup_[i] >= 0) info_[mouthDup_[i]].mirror = mouthDup_[mirrorCol(i)];
    if (eyeLDup_[i] >= 0) info_[eyeLDup_[i]].mirror = eyeRDup_[mirrorCol(i)];
    if (eyeRDup_[i] >= 0) info_[eyeRDup_[i]].mirror = eyeLDup_[mirrorCol(i)];
  }
  skinCount_ = static_cast<int>(info_.size());

  // A vertex as seen from the quad above row `row` (the original) or below it (the copy, on a slit).
  auto below = [&](int i, int row) {
    if (row == mouthRow_ && mouthDup_[i] >= 0) return mouthDup_[i];
    if (row == eyeL_.row && eyeLDup_[i] >= 0) return eyeLDup_[i];
    if (row == eyeR_.row && eyeRDup_[i] >= 0) return eyeRDup_[i];
    return skinIndex(i, row);
  };
  for (int j = 0; j + 1 < rings_; ++j)
    for (int i = 0; i < cols_; ++i) {
      const int n = (i + 1) % cols_;
      // Counter-clockwise seen from outside: along +theta, then up.
      addQuad(skinIndex(i, j), skinIndex(n, j), below(n, j + 1), below(i, j + 1));
    }
  for (int i = 0; i < cols_; ++i) {
    const int n = (i + 1) % cols_;
    addFace({bottom, skinIndex(n, 0), skinIndex(i, 0)});
    addFace({skinIndex(i, rings_ - 1), skinIndex(n, rings_ - 1), top});
  }
}

double HeadMesh::eyeU(const HeadVertex& vi, const EyeSlit& eye, bool leftEye) const {
  // -1 at the inner corner, +1 at the outer one, along the ray azimuth.
  const double a = leftEye ? eye.thetaInner : eye.thetaOuter;
  const double b = leftEye ? eye.thetaOuter : eye.thetaInner;
  const double u = (vi.theta - 0.5 * (a + b)) / (0.5 * (b - a));
  return leftEye ? u : -u;
}

double HeadMesh::lidShift(const HeadVertex& vi, const EyeSlit& eye, bool leftEye, const LidState& lids) const {
  if (vi.row < 0) return 0.0;
  if (leftEye ? vi.theta <= 0.0 : vi.theta >= 0.0) return 0.0;
  const double u = eyeU(vi, eye, leftEye);
  if (std::abs(u) >= 1.0) return 0.0;
  const double ds = (vi.phi - phi_[eye.row]) * eye.radius;
  const bool upperSide = vi.row > eye.row || (vi.row == eye.row && !vi.lowerCopy);
  const double up = L_.upperLidHeight * upperProfile(u);
  const double low = L_.lowerLidHeight * lowerProfile(u);
  if (upperSide) {
    const double margin = lids.upper >= 0.0 ? lids.upper * up : lids.upper * low;
    return margin * (1.0 - smoothstep(0.0, L_.upperLidFalloff, ds));
  }
  return -lids.lower * low * (1.0 - smoothstep(0.0, L_.lowerLidFalloff, -ds));
}

double HeadMesh::mouthShift(const HeadVertex& vi) const {
  // Rays of one grid row climb as the face turns away from C; bending the rows around the mouth down towards the
  // corners keeps the lip line level instead of smiling.
  if (vi.row < 0) return 0.0;
  const double u = std::min(1.5, std::abs(mouthU(vi)));
  return -L_.mouthCornerDrop * u * u * (1.0 - smoothstep(1.5, 3.5, std::abs(mouthDv(vi))));
}

double HeadMesh::featureOffset(const HeadVertex& vi) const {
  if (vi.row < 0) return 0.0;
  double off = 0.0;
  // Lips.
  const double u = mouthU(vi), au = std::abs(u);
  const double dv = mouthDv(vi);
  if (au < 1.6 && std::abs(dv) < 3.0) {
    const double amp = 1.0 - smoothstep(0.55, 1.12, au);
    if (!belowLip(vi) && dv >= 0.0) {
      // Upper lip: vermilion bulging forward up to a ridge at its border, tucked at the seam, with a cupid's bow.
      const double h = 0.85 * std::max(0.2, 1.0 - 0.5 * u * u) + 0.08 * std::exp(-std::pow((au - 0.2) / 0.12, 2));
      const double s = dv / h;
      if (s < 1.0) off += amp * 0.36 * std::pow(std::sin(kPi * s), 0.7);
      off += amp * 0.05 * kernel((s - 1.0) / 0.2);
      off -= amp * 0.1 * kernel(s / 0.3);
      // Philtrum: two faint ridges from the lip up to the nose.
      off +=
          amp * 0.05 * kernel(std::abs(au - 0.13) / 0.09) * smoothstep(0.6, 1.1, s) * (1.0 - smoothstep(1.6, 2.4, dv));
    } else {
      // Lower lip: fuller, then the groove above the chin.
      const double h = std::max(0.2, 1.0 - 0.45 * u * u);
      const double s = std::max(0.0, -dv / h);
      if (s < 1.0) off += amp * 0.45 * std::pow(std::sin(kPi * s), 0.6);
      off -= amp * 0.1 * kernel(s / 0.3);
      off -= (1.0 - smoothstep(0.6, 1.5, au)) * 0.12 * kernel((-dv - 1.6) / 0.6);
    }
    // Mouth corners sit deeper than the lips.
    off -= 0.22 * kernel(std::hypot((au - 1.0) / 0.3, dv / 0.5));
  }
  // Eyelid margins and the upper lid crease.
  for (int e = 0; e < 2; ++e) {
    const bool left = e == 0;
    const EyeSlit& eye = left ? eyeL_ : eyeR_;
    if (left ? vi.theta <= 0.0 : vi.theta >= 0.0) continue;
    const double eu = eyeU(vi, eye, left);
    if (std::abs(eu) > 1.4) continue;
    const double ae = 1.0 - smoothstep(0.7, 1.2, std::abs(eu));
    const double ds = (vi.phi - phi_[eye.row]) * eye.radius;
    const bool upperSide = vi.row > eye.row || (vi.row == eye.row && !vi.lowerCopy);
    // Both margins get the same offset at the slit (the bulges behind them vanish there), so a blink closes exactly.
    if (upperSide) {
      off += ae * (0.07 * kernel((ds - 0.3) / 0.3) - 0.1 * kernel(ds / 0.2));
      off -= ae * 0.1 * kernel((ds - 0.95) / 0.35);
    } else {
      off += ae * (0.05 * kernel((-ds - 0.25) / 0.25) - 0.1 * kernel(ds / 0.2));
    }
  }
  return off;
}

Vec3 HeadMesh::skinPosition(int v, const LidState& left, const LidState& right) const {
  const HeadVertex& vi = info_[v];
  double phi = vi.phi;
  if (vi.row >= 0) {
    phi += lidShift(vi, eyeL_, true, left) / eyeL_.radius;
    phi += lidShift(vi, eyeR_, false, right) / eyeR_.radius;
  }
  phi += mouthShift(vi) / mouthRadius_;
  const Vec3 dir = headRayDirection(vi.theta, phi);
  Vec3 p = L_.rayOrigin + headRayHit(L_, dir) * dir;
  const double off = featureOffset(vi);
  if (off != 0.0) p += off * headNormal(L_, p);
  return p;
}

Eigen::MatrixXd HeadMesh::skinPositions(const LidState& left, const LidState& right) const {
  Eigen::MatrixXd out(skinCount_, 3);
  for (int v = 0; v < skinCount_; ++v) out.row(v) = skinPosition(v, left, right).transpose();
  return out;
}

void HeadMesh::addOrientedQuad(int a, int b, int c, int d, const Vec3& centre, bool inward) {
  const Vec3 n = (vertex(c) - vertex(a)).cross(vertex(d) - vertex(b));
  const Vec3 mid = 0.25 * (vertex(a) + vertex(b) + vertex(c) + vertex(d));
  const bool outward = n.dot(mid - centre) > 0.0;
  if (outward != inward)
    addQuad(a, b, c, d);
  else
    addQuad(d, c, b, a);
}

void HeadMesh::addEyeballs() {
  const int rings = std::max(6, opt_.eyeRings);
  const int segs = std::max(8, opt_.eyeSegments + (opt_.eyeSegments & 1));
  for (int e = 0; e < 2; ++e) {
    const double sx = e == 0 ? 1.0 : -1.0;
    const Vec3 c(sx * L_.eyeCentre.x(), L_.eyeCentre.y(), L_.eyeCentre.z());
    const int base = static_cast<int>(info_.size());
    const int otherBase = e == 0 ? base + rings * segs + 2 : base - rings * segs - 2;
    // Rings around the gaze axis (+z); the front pole is the pupil. The cornea bulges in front of the iris.
    auto point = [&](double beta, double psi) {
      double r = L_.eyeRadius;
      if (beta < 0.62) r += 0.09 * std::pow(1.0 - std::pow(beta / 0.62, 2), 2);
      return Vec3(c.x() + sx * r * std::sin(beta) * std::cos(psi), c.y() + r * std::sin(beta) * std::sin(psi),
                  c.z() + r * std::cos(beta));
    };
    std::vector<Vec3> pts;
    pts.push_back(point(0.0, 0.0));
    for (int k = 0; k < rings; ++k) {
      // Finer rings in front, where the iris and the lids are.
      const double t = (k + 1.0) / (rings + 1.0);
      const double beta = kPi * (0.55 * t + 0.45 * t * t);
      for (int l = 0; l < segs; ++l) pts.push_back(point(beta, 2.0 * kPi * l / segs));
    }
    pts.push_back(point(kPi, 0.0));
    appendVertices(pts);
    // Mirror of (ring k, segment l) on the other eye: psi -> pi - psi, since x is flipped by sx already the
    // same (k, l) is the mirror image.
    for (size_t i = 0; i < pts.size(); ++i) {
      HeadVertex vi;
      vi.part = e == 0 ? HeadPart::EyeLeft : HeadPart::EyeRight;
      vi.mirror = otherBase + static_cast<int>(i);
      info_.push_back(vi);
    }
    const int front = base, back = base + rings * segs + 1;
    auto id = [&](int k, int l) { return base + 1 + k * segs + ((l % segs) + segs) % segs; };
    for (int l = 0; l < segs; ++l) {
      const int a = id(0, l), b = id(0, l + 1);
      const Vec3 n = (vertex(a) - vertex(front)).cross(vertex(b) - vertex(front));
      if (n.z() > 0.0)
        addFace({front, a, b});
      else
        addFace({front, b, a});
      const int ca = id(rings - 1, l), cb = id(rings - 1, l + 1);
      const Vec3 m = (vertex(cb) - vertex(back)).cross(vertex(ca) - vertex(back));
      if (m.z() < 0.0)
        addFace({back, cb, ca});
      else
        addFace({back, ca, cb});
    }
    for (int k = 0; k + 1 < rings; ++k)
      for (int l = 0; l < segs; ++l) addOrientedQuad(id(k, l), id(k, l + 1), id(k + 1, l + 1), id(k + 1, l), c, false);
  }
}

void HeadMesh::addTeeth() {
  // Two arches of rounded boxes bent along parabolas behind the lips; the lower one sits just behind the upper one
  // (overbite). Each section has four corners: front-top, front-bottom, back-bottom, back-top.
  const int sections = 17;
  const double seamY = lipCentre_.y(), seamZ = lipCentre_.z();
  for (int t = 0; t < 2; ++t) {
    const bool upper = t == 0;
    const double halfWidth = upper ? 2.15 : 1.95, depth = upper ? 2.4 : 2.2;
    const double frontZ = seamZ - (upper ? 0.8 : 1.22);
    const double top = upper ? seamY + 0.9 : seamY - 0.02, bottom = upper ? seamY - 0.12 : seamY - 0.95;
    const double thick = 0.45;
    const int base = static_cast<int>(info_.size());
    std::vector<Vec3> pts;
    for (int k = 0; k < sections; ++k) {
      const double s = -1.0 + 2.0 * k / (sections - 1);
      const Vec3 c(s * halfWidth, 0.0, frontZ - depth * s * s);
      const Vec3 tangent = Vec3(halfWidth, 0.0, -2.0 * depth * s).normalized();
      const Vec3 out(-tangent.z(), 0.0, tangent.x());  // points forward/outward from the arch
      pts.push_back(c + Vec3(0, top, 0));
      pts.push_back(c + Vec3(0, bottom, 0));
      pts.push_back(c - thick * out + Vec3(0, bottom, 0));
      pts.push_back(c - thick * out + Vec3(0, top, 0));
    }
    appendVertices(pts);
    for (int k = 0; k < sections; ++k)
      for (int q = 0; q < 4; ++q) {
        HeadVertex vi;
        vi.part = upper ? HeadPart::TeethUpper : HeadPart::TeethLower;
        vi.mirror = base + 4 * (sections - 1 - k) + q;
        info_.push_back(vi);
      }
    auto id = [&](int k, int q) { return base + 4 * k + (q % 4); };
    for (int k = 0; k + 1 < sections; ++k) {
      const Vec3 mid = 0.5 * (pts[4 * k] + pts[4 * k + 2]);
      for (int q = 0; q < 4; ++q) addOrientedQuad(id(k, q), id(k, q + 1), id(k + 1, q + 1), id(k + 1, q), mid, false);
    }
    // End caps face along the arch.
    for (int end = 0; end < 2; ++end) {
      const int k = end == 0 ? 0 : sections - 1;
      const int kn = end == 0 ? 1 : sections - 2;
      const Vec3 inner = 0.5 * (pts[4 * kn] + pts[4 * kn + 2]);
      addOrientedQuad(id(k, 0), id(k, 1), id(k, 2), id(k, 3), inner, false);
    }
  }
}

void HeadMesh::addMouthBag() {
  // An ellipsoidal cup behind the lips, open towards them and facing inwards, so an open mouth shows a cavity.
  const int rings = 8, segs = 20;
  const Vec3 c(0.0, lipCentre_.y() - 0.2, lipCentre_.z() - 3.0);
  const Vec3 r(3.0, 1.9, 2.5);
  const double openBeta = 0.75;  // half-angle of the opening around +z
  const int base = static_cast<int>(info_.size());
  std::vector<Vec3> pts;
  for (int k = 0; k < rings; ++k) {
    const double beta = openBeta + (kPi - openBeta) * k / rings;
    for (int l = 0; l < segs; ++l) {
      const double psi = 2.0 * kPi * l / segs;
      pts.push_back(c + Vec3(r.x() * std::sin(beta) * std::cos(psi), r.y() * std::sin(beta) * std::sin(psi),
                             r.z() * std::cos(beta)));
    }
  }
  pts.push_back(c + Vec3(0, 0, -r.z()));
  appendVertices(pts);
  for (int k = 0; k < rings; ++k)
    for (int l = 0; l < segs; ++l) {
      HeadVertex vi;
      vi.part = HeadPart::MouthBag;
      vi.mirror = base + k * segs + (segs / 2 - l + segs) % segs;  // psi -> pi - psi
      info_.push_back(vi);
    }
  {
    HeadVertex vi;
    vi.part = HeadPart::MouthBag;
    vi.mirror = base + rings * segs;
    info_.push_back(vi);
  }
  auto id = [&](int k, int l) { return base + k * segs + (l % segs); };
  for (int k = 0; k + 1 < rings; ++k)
    for (int l = 0; l < segs; ++l) addOrientedQuad(id(k, l), id(k, l + 1), id(k + 1, l + 1), id(k + 1, l), c, true);
  const int back = base + rings * segs;
  for (int l = 0; l < segs; ++l) {
    const int a = id(rings - 1, l), b = id(rings - 1, l + 1);
    const Vec3 n = (vertex(b) - vertex(a)).cross(vertex(back) - vertex(a));
    const Vec3 mid = (vertex(a) + vertex(b) + vertex(back)) / 3.0;
    if (n.dot(mid - c) < 0.0)
      addFace({a, b, back});
    else
      addFace({back, b, a});
  }
}

void HeadMesh::appendVertices(const std::vector<Vec3>& pts) {
  Eigen::MatrixXd grown(neutral_.rows() + static_cast<int>(pts.size()), 3);
  grown.topRows(neutral_.rows()) = neutral_;
  for (size_t i = 0; i < pts.size(); ++i) grown.row(neutral_.rows() + static_cast<int>(i)) = pts[i].transpose();
  neutral_ = grown;
}

Eigen::MatrixXd HeadMesh::mirrored(const Eigen::MatrixXd& delta) const {
  Eigen::MatrixXd out(delta.rows(), 3);
  for (int v = 0; v < delta.rows(); ++v) {
    const int m = info_[v].mirror;
    out(v, 0) = -delta(m, 0);
    out(v, 1) = delta(m, 1);
    out(v, 2) = delta(m, 2);
  }
  return out;
}

Eigen::MatrixXd HeadMesh::symmetrised(const Eigen::MatrixXd& delta) const {
  // (a + b) / 2 with IEEE addition is commutative, so vertex and mirror get exactly mirrored values.
  const Eigen::MatrixXd m = mirrored(delta);
  Eigen::MatrixXd out(delta.rows(), 3);
  for (int v = 0; v < delta.rows(); ++v)
    for (int k = 0; k < 3; ++k) out(v, k) = 0.5 * (delta(v, k) + m(v, k));
  for (int v = 0; v < delta.rows(); ++v)
    if (info_[v].mirror == v) out(v, 0) = 0.0;
  return out;
}

}  // namespace blendmap::core::demo
