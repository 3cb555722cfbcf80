#include "core/demo/demo_rig.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

// How the head is made
// --------------------
// The skin is a latitude/longitude grid of rays cast from a point C inside the skull. Each ray stops where it first
// leaves a smooth implicit head (a signed distance function built from ellipsoids and capsules with smooth unions).
// The head is shaped to be star-shaped around C, so every grid vertex is one ray hit and the grid does not fold. Rows
// and columns are spaced by a density that is high over the face and low over the back of the head.
//
// Features that must line up exactly with the mesh are cut in grid space rather than in the implicit: the mouth and
// the two eye openings are stretches of one grid row whose vertices (between two corner columns) are duplicated, a
// slit, so the upper and the lower lip (lid) are separate edges of the surface. The eye slits are opened by sliding the
// lid rows along the surface (a warp of the ray elevation) over a lid shell that wraps the eyeball; blink, wide and
// squint are the same warp with other lid openings, so the lids slide over the eye instead of cutting through it. Lips,
// lid margins and the lid crease are offsets along the surface normal, computed from grid coordinates so they travel
// with their vertices. All other poses are displacement fields with compact smooth falloffs (Wendland-like (1-d^2)^3
// kernels), so every pose is exactly zero outside its region.
//
// Symmetry is enforced rather than hoped for: the grid columns are mirror pairs, the neutral is averaged with its
// mirror image and each _R pose is the mirror of its _L twin, so floating-point asymmetry in libm cannot leak in.

namespace blendmap::core {

namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

double clamp01(double x) {
  return std::min(1.0, std::max(0.0, x));
}
double smoothstep(double e0, double e1, double x) {
  const double t = clamp01((x - e0) / (e1 - e0));
  return t * t * (3.0 - 2.0 * t);
}
/// Compact smooth kernel: 1 at d = 0, 0 with zero slope and curvature at |d| >= 1.
double kernel(double d) {
  if (std::abs(d) >= 1.0) return 0.0;
  const double s = 1.0 - d * d;
  return s * s * s;
}
/// Kernel over an axis-aligned ellipsoidal region.
double region(const Vec3& p, const Vec3& centre, const Vec3& radii) {
  return kernel((p - centre).cwiseQuotient(radii).norm());
}
/// As region(), but fully on out to `plateau` (a fraction of the radii) before falling off, for poses that move a
/// whole feature (both lips) rather than a point.
double regionPlateau(const Vec3& p, const Vec3& centre, const Vec3& radii, double plateau) {
  const double d = (p - centre).cwiseQuotient(radii).norm();
  return d <= plateau ? 1.0 : kernel((d - plateau) / (1.0 - plateau));
}
/// As region(), but with a different vertical radius below the centre (brows must not reach down into the lids).
double regionSplitY(const Vec3& p, const Vec3& centre, const Vec3& radii, double radiusBelow) {
  Vec3 r = radii;
  if (p.y() < centre.y()) r.y() = radiusBelow;
  return region(p, centre, r);
}

// ---- Implicit head -------------------------------------------------------------------------------------------------

double smin(double a, double b, double k) {
  const double h = clamp01(0.5 + 0.5 * (b - a) / k);
  return b + (a - b) * h - k * h * (1.0 - h);
}
double smax(double a, double b, double k) {
  return -smin(-a, -b, k);
}

double sdEllipsoid(const Vec3& p, const Vec3& c, const Vec3& r) {
  const Vec3 q = p - c;
  const double k0 = q.cwiseQuotient(r).norm();
  const double k1 = q.cwiseQuotient(r.cwiseProduct(r)).norm();
  if (k1 < 1e-12) return -r.minCoeff();
  return k0 * (k0 - 1.0) / k1;
}
double sdCapsule(const Vec3& p, const Vec3& a, const Vec3& b, double ra, double rb) {
  const Vec3 ab = b - a;
  const double t = clamp01((p - a).dot(ab) / ab.squaredNorm());
  return (p - (a + t * ab)).norm() - (ra + (rb - ra) * t);
}

/// Fixed layout of the face, centimetres. Values that depend on the grid (the exact rows of the slits) are filled in
/// by DemoBuilder.
struct Layout {
  Vec3 rayOrigin{0.0, 1.0, 0.0};  // C: every skin vertex is on a ray from here
  double eyeRadius = 1.25;
  double lidGap = 0.18;           // lid shell radius minus eyeball radius: room for the lid to slide over the cornea
  Vec3 eyeCentre{3.2, 0.8, 6.3};  // left eye; y is adjusted so the pupil lies exactly on the eye slit row
  double upperLidHeight = 0.44;   // neutral opening of the upper lid above the slit at its peak, cm
  double lowerLidHeight = 0.40;   // ... and of the lower lid below it
  double upperLidFalloff = 1.2;   // how far above the slit the lid warp reaches, cm (> 1.5x the largest opening)
  double lowerLidFalloff = 1.1;
  Vec3 lipSeam{0.0, -6.4, 8.9};    // desired middle of the lip line (its row is snapped to the grid)
  double mouthCornerX = 2.45;      // half-width of the mouth, cm (snapped to a column)
  double mouthCornerDrop = 0.3;    // how far the rows are bent down at the mouth corners, cm
  Vec3 jawHinge{0.0, -1.5, -0.5};  // effective jaw rotation axis (parallel to x), near the ears
  double jawOpenDegrees = 15.0;
};

double headSdf(const Layout& L, const Vec3& q) {
  // Folding x makes the implicit symmetric by construction; features that cross the mid-plane are centred on it.
  const Vec3 p(std::abs(q.x()), q.y(), q.z());
  double d = sdEllipsoid(p, {0.0, 2.6, -1.0}, {7.5, 9.4, 9.8});         // cranium and forehead
  d = smin(d, sdEllipsoid(p, {0.0, -3.4, 3.9}, {5.0, 4.4, 4.3}), 2.0);  // upper face
  double jaw = sdCapsule(p, {0.0, -9.3, 4.4}, {5.0, -7.6, -0.4}, 1.3, 1.3);
  jaw = smin(jaw, sdCapsule(p, {5.0, -7.6, -0.4}, {5.9, -2.0, -1.2}, 1.3, 1.2), 1.0);  // ramus up to the ear
  d = smin(d, jaw, 3.0);
  d = smin(d, sdEllipsoid(p, {0.0, -9.4, 6.2}, {2.6, 1.7, 1.6}), 2.0);           // chin
  d = smin(d, sdEllipsoid(p, {3.3, -6.4, 3.8}, {2.1, 2.4, 2.8}), 2.0);           // lower cheek
  d = smin(d, sdEllipsoid(p, {0.0, -6.0, 5.0}, {3.2, 3.2, 3.6}), 1.5);           // muzzle around the mouth
  d = smin(d, sdEllipsoid(p, {3.8, -2.8, 4.2}, {2.8, 2.8, 2.8}), 2.5);           // cheek
  d = smin(d, sdEllipsoid(p, {4.7, -0.5, 4.6}, {2.2, 1.3, 2.0}), 1.5);           // cheekbone
  d = smin(d, sdEllipsoid(p, {5.2, -2.6, 1.6}, {2.0, 3.6, 3.4}), 2.5);           // side of the face, over the masseter
  d = smin(d, sdCapsule(p, {0.0, 2.3, 8.0}, {3.2, 2.6, 7.4}, 0.75, 0.65), 1.5);  // brow ridge, inner part
  d = smin(d, sdCapsule(p, {3.2, 2.6, 7.4}, {5.3, 2.1, 5.7}, 0.65, 0.45), 1.5);  // brow ridge, outer part
  d = smax(d, -sdEllipsoid(p, {3.3, 0.6, 7.9}, {2.0, 1.3, 1.6}), 1.0);           // eye socket
  d = smin(d, (p - L.eyeCentre).norm() - (L.eyeRadius + L.lidGap), 0.35);        // lid shell over the eyeball
  double nose = sdCapsule(p, {0.0, 1.4, 8.0}, {0.0, -2.5, 9.9}, 0.55, 0.75);     // bridge
  nose = smin(nose, (p - Vec3(0.0, -2.75, 9.8)).norm() - 0.85, 0.5);             // tip
  nose = smin(nose, sdEllipsoid(p, {0.0, -2.2, 8.4}, {1.0, 2.2, 1.5}), 0.5);     // body
  nose = smin(nose, sdEllipsoid(p, {1.2, -3.1, 8.7}, {0.75, 0.65, 0.85}), 0.4);  // wing of the nose
  nose = smin(nose, sdCapsule(p, {0.0, -3.0, 9.7}, {0.0, -3.8, 8.6}, 0.35, 0.35), 0.3);  // columella
  d = smin(d, nose, 0.6);
  // Neck: an elliptic cylinder with a rounded flat bottom (the head is a bust), capped inside the head.
  const double neckSide = (Vec3(p.x() / 5.0, 0.0, (p.z() + 0.8) / 4.8).norm() - 1.0) * 4.8;
  double neck = smax(neckSide, -15.0 - p.y(), 0.8);
  neck = smax(neck, p.y() + 1.0, 0.5);
  d = smin(d, neck, 2.0);
  d = smin(d, sdEllipsoid(p, {7.5, -0.5, -1.4}, {1.0, 2.9, 1.8}), 0.6);  // ear
  return d;
}

Vec3 rayDirection(double theta, double phi) {
  return {std::cos(phi) * std::sin(theta), std::sin(phi), std::cos(phi) * std::cos(theta)};
}

/// Distance along a ray from the layout's origin to the first exit from the head.
double rayHit(const Layout& L, const Vec3& dir) {
  const double step = 0.2;
  double inside = 0.0, t = step;
  while (t < 40.0 && headSdf(L, L.rayOrigin + t * dir) < 0.0) {
    inside = t;
    t += step;
  }
  double outside = t;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (inside + outside);
    (headSdf(L, L.rayOrigin + mid * dir) < 0.0 ? inside : outside) = mid;
  }
  return 0.5 * (inside + outside);
}

Vec3 sdfNormal(const Layout& L, const Vec3& p) {
  const double h = 0.01;
  Vec3 g(headSdf(L, p + Vec3(h, 0, 0)) - headSdf(L, p - Vec3(h, 0, 0)),
         headSdf(L, p + Vec3(0, h, 0)) - headSdf(L, p - Vec3(0, h, 0)),
         headSdf(L, p + Vec3(0, 0, h)) - headSdf(L, p - Vec3(0, 0, h)));
  const double n = g.norm();
  return n > 0.0 ? Vec3(g / n) : Vec3(0, 0, 1);
}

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

// ---- Mesh building -------------------------------------------------------------------------------------------------

enum class Part { Skin, EyeLeft, EyeRight, TeethUpper, TeethLower, MouthBag };

/// Per-vertex bookkeeping used by the pose fields.
struct VertexInfo {
  Part part = Part::Skin;
  int mirror = -1;                // index of the mirror-image vertex (x -> -x)
  int row = -1;                   // skin grid row (-1 for the poles and other parts)
  int col = -1;                   // skin grid column
  bool lowerCopy = false;         // the lower-side duplicate of a slit vertex
  double theta = 0.0, phi = 0.0;  // unwarped ray angles of skin vertices
};

/// Lid opening of one eye: multiples of the neutral upper and lower lid heights. A negative upper value puts the
/// upper margin below the slit, on the lower lid's profile, so that upper = -lower closes the eye exactly.
struct LidState {
  double upper = 1.0;
  double lower = 1.0;
};

struct EyeSlit {
  int row = 0;
  int innerCol = 0, outerCol = 0;  // grid columns of the two corners (shared by both lids)
  double thetaInner = 0.0, thetaOuter = 0.0;
  double radius = 8.0;  // distance from C to the pupil: converts cm on the surface to ray angle
};

class DemoBuilder {
 public:
  explicit DemoBuilder(const DemoRigOptions& o) : opt_(o) {
    cols_ = std::max(48, o.skinColumns + (o.skinColumns & 1));
    rings_ = std::max(40, o.skinRings);
  }

  Rig build();

 private:
  // Grid and layout
  void makeGrid();
  void makeSkinTopology();
  int skinIndex(int col, int row) const { return row * cols_ + col; }
  int mirrorCol(int col) const { return (cols_ - col) % cols_; }

  // Geometry
  Vec3 skinPosition(int v, const LidState& left, const LidState& right) const;
  double lidShift(const VertexInfo& vi, const EyeSlit& eye, bool leftEye, const LidState& lids) const;
  double featureOffset(const VertexInfo& vi) const;
  double mouthShift(const VertexInfo& vi) const;
  Eigen::MatrixXd skinPositions(const LidState& left, const LidState& right) const;
  void addEyeballs();
  void addTeeth();
  void addMouthBag();
  Vec3 vertex(int i) const { return neutral_.row(i).transpose(); }
  void addQuad(int a, int b, int c, int d) { addFace({a, b, c, d}); }
  void addFace(std::initializer_list<int> ids) {
    for (int id : ids) faceIndices_.push_back(id);
    faceOffsets_.push_back(static_cast<int>(faceIndices_.size()));
  }
  /// Adds a quad facing away from (or, when inward, towards) `centre`.
  void addOrientedQuad(int a, int b, int c, int d, const Vec3& centre, bool inward);

  // Mouth and eye coordinates of skin vertices
  double mouthU(const VertexInfo& vi) const { return vi.theta / mouthCornerTheta_; }
  double mouthDv(const VertexInfo& vi) const { return (vi.phi - mouthPhi_) * mouthRadius_; }
  bool belowLip(const VertexInfo& vi) const {
    return vi.row >= 0 && (vi.row < mouthRow_ || (vi.row == mouthRow_ && vi.lowerCopy));
  }
  double eyeU(const VertexInfo& vi, const EyeSlit& eye, bool leftEye) const;

  // Poses
  void computeWeights();
  Eigen::MatrixXd field(const std::function<Vec3(int)>& f) const;
  Eigen::MatrixXd mirrored(const Eigen::MatrixXd& delta) const;
  Eigen::MatrixXd symmetrised(const Eigen::MatrixXd& delta) const;
  Eigen::MatrixXd lidPose(const LidState& lids) const;  // left eye only
  Eigen::MatrixXd jawRotation(double degrees, const std::vector<double>& weight) const;
  void addPosePair(const std::string& base, const Eigen::MatrixXd& left);
  void addPose(const std::string& name, const Eigen::MatrixXd& delta);
  void makePoses();

  DemoRigOptions opt_;
  Layout L_;
  int cols_ = 0, rings_ = 0;
  std::vector<double> theta_, phi_;
  int mouthRow_ = 0, mouthCornerCol_ = 0;  // mouthCornerCol_: the +x corner column
  double mouthPhi_ = 0.0, mouthCornerTheta_ = 0.3, mouthRadius_ = 10.5;
  EyeSlit eyeL_, eyeR_;
  std::vector<int> mouthDup_, eyeLDup_, eyeRDup_;  // per column: index of the lower copy, or -1

  std::vector<VertexInfo> info_;
  Eigen::MatrixXd rawSkin_;  // skin positions before symmetrisation
  Eigen::MatrixXd neutral_;
  Eigen::MatrixXd normals_;
  std::vector<int> faceOffsets_{0};
  std::vector<int> faceIndices_;
  int skinCount_ = 0;

  // Derived landmarks (neutral, left side) and weights
  Vec3 mouthCorner_, lipCentre_;
  std::vector<double> lowerSide_;  // 1 on the jaw side of the lip line, 0 above, smooth beyond the mouth corners
  std::vector<double> jawWeight_;  // how much of the jaw motion each vertex follows

  std::vector<std::string> poseNames_;
  std::vector<Eigen::MatrixXd> deltas_;
};

void DemoBuilder::makeGrid() {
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
    const Vec3 seamDir = rayDirection(0.0, mouthPhi_);
    mouthRadius_ = rayHit(L_, seamDir);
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

void DemoBuilder::makeSkinTopology() {
  info_.clear();
  for (int j = 0; j < rings_; ++j)
    for (int i = 0; i < cols_; ++i) {
      VertexInfo vi;
      vi.row = j;
      vi.col = i;
      vi.theta = theta_[i];
      vi.phi = phi_[j];
      vi.mirror = skinIndex(mirrorCol(i), j);
      info_.push_back(vi);
    }
  const int bottom = static_cast<int>(info_.size());
  {
    VertexInfo vi;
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
      VertexInfo vi = info_[skinIndex(i, row)];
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

double DemoBuilder::eyeU(const VertexInfo& vi, const EyeSlit& eye, bool leftEye) const {
  // -1 at the inner corner, +1 at the outer one, along the ray azimuth.
  const double a = leftEye ? eye.thetaInner : eye.thetaOuter;
  const double b = leftEye ? eye.thetaOuter : eye.thetaInner;
  const double u = (vi.theta - 0.5 * (a + b)) / (0.5 * (b - a));
  return leftEye ? u : -u;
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

double DemoBuilder::lidShift(const VertexInfo& vi, const EyeSlit& eye, bool leftEye, const LidState& lids) const {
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

double DemoBuilder::mouthShift(const VertexInfo& vi) const {
  // Rays of one grid row climb as the face turns away from C; bending the rows around the mouth down towards the
  // corners keeps the lip line level instead of smiling.
  if (vi.row < 0) return 0.0;
  const double u = std::min(1.5, std::abs(mouthU(vi)));
  return -L_.mouthCornerDrop * u * u * (1.0 - smoothstep(1.5, 3.5, std::abs(mouthDv(vi))));
}

double DemoBuilder::featureOffset(const VertexInfo& vi) const {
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

Vec3 DemoBuilder::skinPosition(int v, const LidState& left, const LidState& right) const {
  const VertexInfo& vi = info_[v];
  double phi = vi.phi;
  if (vi.row >= 0) {
    phi += lidShift(vi, eyeL_, true, left) / eyeL_.radius;
    phi += lidShift(vi, eyeR_, false, right) / eyeR_.radius;
  }
  phi += mouthShift(vi) / mouthRadius_;
  const Vec3 dir = rayDirection(vi.theta, phi);
  Vec3 p = L_.rayOrigin + rayHit(L_, dir) * dir;
  const double off = featureOffset(vi);
  if (off != 0.0) p += off * sdfNormal(L_, p);
  return p;
}

Eigen::MatrixXd DemoBuilder::skinPositions(const LidState& left, const LidState& right) const {
  Eigen::MatrixXd out(skinCount_, 3);
  for (int v = 0; v < skinCount_; ++v) out.row(v) = skinPosition(v, left, right).transpose();
  return out;
}

void DemoBuilder::addOrientedQuad(int a, int b, int c, int d, const Vec3& centre, bool inward) {
  const Vec3 n = (vertex(c) - vertex(a)).cross(vertex(d) - vertex(b));
  const Vec3 mid = 0.25 * (vertex(a) + vertex(b) + vertex(c) + vertex(d));
  const bool outward = n.dot(mid - centre) > 0.0;
  if (outward != inward)
    addQuad(a, b, c, d);
  else
    addQuad(d, c, b, a);
}

void DemoBuilder::addEyeballs() {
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
    Eigen::MatrixXd grown(neutral_.rows() + static_cast<int>(pts.size()), 3);
    grown.topRows(neutral_.rows()) = neutral_;
    for (size_t i = 0; i < pts.size(); ++i) grown.row(neutral_.rows() + static_cast<int>(i)) = pts[i].transpose();
    neutral_ = grown;
    // Mirror of (ring k, segment l) on the other eye: psi -> pi - psi, since x is flipped by sx already the
    // same (k, l) is the mirror image.
    for (size_t i = 0; i < pts.size(); ++i) {
      VertexInfo vi;
      vi.part = e == 0 ? Part::EyeLeft : Part::EyeRight;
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

void DemoBuilder::addTeeth() {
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
    Eigen::MatrixXd grown(neutral_.rows() + static_cast<int>(pts.size()), 3);
    grown.topRows(neutral_.rows()) = neutral_;
    for (size_t i = 0; i < pts.size(); ++i) grown.row(neutral_.rows() + static_cast<int>(i)) = pts[i].transpose();
    neutral_ = grown;
    for (int k = 0; k < sections; ++k)
      for (int q = 0; q < 4; ++q) {
        VertexInfo vi;
        vi.part = upper ? Part::TeethUpper : Part::TeethLower;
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

void DemoBuilder::addMouthBag() {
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
  Eigen::MatrixXd grown(neutral_.rows() + static_cast<int>(pts.size()), 3);
  grown.topRows(neutral_.rows()) = neutral_;
  for (size_t i = 0; i < pts.size(); ++i) grown.row(neutral_.rows() + static_cast<int>(i)) = pts[i].transpose();
  neutral_ = grown;
  for (int k = 0; k < rings; ++k)
    for (int l = 0; l < segs; ++l) {
      VertexInfo vi;
      vi.part = Part::MouthBag;
      vi.mirror = base + k * segs + (segs / 2 - l + segs) % segs;  // psi -> pi - psi
      info_.push_back(vi);
    }
  {
    VertexInfo vi;
    vi.part = Part::MouthBag;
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

// ---- Poses ---------------------------------------------------------------------------------------------------------

Eigen::MatrixXd DemoBuilder::field(const std::function<Vec3(int)>& f) const {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(neutral_.rows(), 3);
  for (int v = 0; v < neutral_.rows(); ++v) d.row(v) = f(v).transpose();
  return d;
}

Eigen::MatrixXd DemoBuilder::mirrored(const Eigen::MatrixXd& delta) const {
  Eigen::MatrixXd out(delta.rows(), 3);
  for (int v = 0; v < delta.rows(); ++v) {
    const int m = info_[v].mirror;
    out(v, 0) = -delta(m, 0);
    out(v, 1) = delta(m, 1);
    out(v, 2) = delta(m, 2);
  }
  return out;
}

Eigen::MatrixXd DemoBuilder::symmetrised(const Eigen::MatrixXd& delta) const {
  // (a + b) / 2 with IEEE addition is commutative, so vertex and mirror get exactly mirrored values.
  const Eigen::MatrixXd m = mirrored(delta);
  Eigen::MatrixXd out(delta.rows(), 3);
  for (int v = 0; v < delta.rows(); ++v)
    for (int k = 0; k < 3; ++k) out(v, k) = 0.5 * (delta(v, k) + m(v, k));
  for (int v = 0; v < delta.rows(); ++v)
    if (info_[v].mirror == v) out(v, 0) = 0.0;
  return out;
}

Eigen::MatrixXd DemoBuilder::lidPose(const LidState& lids) const {
  // Differences against the unsymmetrised skin, so that everything the lids do not move is exactly zero.
  const Eigen::MatrixXd skin = skinPositions(lids, LidState{});
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(neutral_.rows(), 3);
  for (int v = 0; v < skinCount_; ++v)
    if (info_[v].theta > 0.0) d.row(v) = skin.row(v) - rawSkin_.row(v);
  return d;
}

Eigen::MatrixXd DemoBuilder::jawRotation(double degrees, const std::vector<double>& weight) const {
  const Vec3& h = L_.jawHinge;
  return field([&](int v) {
    if (weight[v] == 0.0) return Vec3(Vec3::Zero());
    const Vec3 p = neutral_.row(v).transpose();
    const double a = weight[v] * degrees * kPi / 180.0;  // positive: the chin goes down and back
    const double y = p.y() - h.y(), z = p.z() - h.z();
    const Vec3 q(p.x(), h.y() + y * std::cos(a) - z * std::sin(a), h.z() + y * std::sin(a) + z * std::cos(a));
    return Vec3(q - p);
  });
}

void DemoBuilder::computeWeights() {
  const int n = static_cast<int>(neutral_.rows());
  lowerSide_.assign(n, 0.0);
  jawWeight_.assign(n, 0.0);
  const Vec3& h = L_.jawHinge;
  auto hingeAngle = [&](const Vec3& p) { return std::atan2(p.y() - h.y(), p.z() - h.z()); };
  const double seamAngle = hingeAngle(lipCentre_);
  // Per column, the hinge angle of the lip line's row: the jaw boundary follows that row across the cheek (rising a
  // little towards the ear) instead of a plane, which would pass above the receding mouth corners.
  std::vector<double> rowAngle(cols_);
  for (int i = 0; i < cols_; ++i) rowAngle[i] = hingeAngle(vertex(skinIndex(i, mouthRow_)));
  for (int v = 0; v < n; ++v) {
    const VertexInfo& vi = info_[v];
    const Vec3 p = vertex(v);
    double side = 0.0;
    double w = 1.0;
    if (vi.part == Part::TeethLower) {
      side = 1.0;
    } else if (vi.part == Part::MouthBag) {
      side = smoothstep(lipCentre_.y() + 0.4, lipCentre_.y() - 1.3, p.y());
    } else if (vi.part == Part::Skin) {
      // Inside the mouth the lip line is a hard edge (the slit); beyond the corners the jaw's share of the skin
      // fades over a band that widens towards the ear, so the cheek stretches.
      const double au = vi.row >= 0 ? std::abs(mouthU(vi)) : 0.0;
      const double dv = vi.row >= 0 ? mouthDv(vi) : -10.0;
      if (vi.row >= 0 && au < 1.0 - 1e-9 && std::abs(dv) < 4.0) {
        side = belowLip(vi) ? 1.0 : 0.0;
      } else {
        // Far back along the cheek the lip row's angle about the hinge means nothing (it swings through 90 degrees
        // near the axis), so the boundary settles to a fixed angle a little above the lip line.
        const double rowRef = vi.row >= 0 ? rowAngle[vi.col] : seamAngle;
        const double ref = rowRef + (seamAngle + 0.15 - rowRef) * smoothstep(1.3, 2.3, au);
        const double band = 0.06 + 0.3 * smoothstep(1.0, 1.9, au);
        side = smoothstep(ref + band, ref - band, hingeAngle(p));
      }
      side *= smoothstep(h.z() - 3.0, h.z() + 1.5, p.z());  // not behind the hinge
      side *= smoothstep(-14.5, -11.5, p.y());              // the neck stays put and the throat stretches
      // The lips near the seam lag the teeth a little, and more towards the corners, so the opening is a rounded
      // slot rather than a box; past the corners this fades out.
      const double u = std::min(1.0, au);
      const double lip = (1.0 - smoothstep(0.0, 1.8, std::abs(dv))) * (1.0 - smoothstep(1.0, 1.7, au));
      w = 1.0 - lip * (0.25 + 0.45 * (1.0 - std::sqrt(1.0 - u * u)));
    }
    lowerSide_[v] = side;
    w *= side;
    jawWeight_[v] = w;
  }
}

void DemoBuilder::addPose(const std::string& name, const Eigen::MatrixXd& delta) {
  poseNames_.push_back(name);
  deltas_.push_back(delta * opt_.poseStrength);
}

void DemoBuilder::addPosePair(const std::string& base, const Eigen::MatrixXd& left) {
  addPose(base + "_L", left);
  addPose(base + "_R", mirrored(left));
}

void DemoBuilder::makePoses() {
  const Eigen::MatrixXd& N = neutral_;
  auto pos = [&](int v) { return Vec3(N.row(v).transpose()); };
  auto isSkin = [&](int v) { return info_[v].part == Part::Skin; };
  auto skinField = [&](const std::function<Vec3(int, const Vec3&)>& f) {
    return field([&](int v) { return isSkin(v) ? f(v, pos(v)) : Vec3::Zero(); });
  };
  const Vec3 C = mouthCorner_;
  const double ym = lipCentre_.y();
  const double zf = lipCentre_.z();
  // Lip band: 1 on the lips near the seam, 0 beyond the corners and away from the mouth.
  auto lipBand = [&](int v, double reach) {
    const VertexInfo& vi = info_[v];
    if (vi.row < 0) return 0.0;
    return (1.0 - smoothstep(0.6, 1.2, std::abs(mouthU(vi)))) * (1.0 - smoothstep(0.0, reach, std::abs(mouthDv(vi))));
  };
  auto dv = [&](int v) { return info_[v].row >= 0 ? mouthDv(info_[v]) : 0.0; };

  // Brows: the region stops above the lid margins (the lower radius is short).
  addPosePair("browDown", skinField([&](int v, const Vec3& p) {
                const double w = regionSplitY(p, {2.5, 2.6, 8.0}, {2.8, 1.6, 4.0}, 1.15);
                const double medial = 0.6 + 0.4 * (1.0 - smoothstep(1.0, 5.0, p.x()));
                const double glabella = region(p, {0.5, 2.1, 8.5}, {1.1, 1.2, 3.0});
                return Vec3(Vec3(-0.25, -0.5, 0.12) * w * medial + Vec3(-0.12, -0.05, 0.14) * glabella);
              }));
  addPosePair("browInnerUp", skinField([&](int v, const Vec3& p) {
                const double w = regionSplitY(p, {1.4, 2.9, 8.0}, {2.0, 2.6, 4.0}, 1.3);
                return Vec3(Vec3(0.05, 0.75, -0.05) * w);
              }));
  addPosePair("browOuterUp", skinField([&](int v, const Vec3& p) {
                const double w = regionSplitY(p, {4.5, 2.5, 6.8}, {2.3, 2.5, 4.0}, 1.3);
                return Vec3(Vec3(0.05, 0.7, 0.0) * w);
              }));
  // Lids slide over the eyeball (see lidShift).
  addPosePair("eyeBlink", lidPose({-0.85, 0.85}));
  addPosePair("eyeWide", lidPose({1.7, 1.15}));
  {
    Eigen::MatrixXd squint = lidPose({0.78, 0.45});
    squint += skinField([&](int v, const Vec3& p) {
      const double bunch = region(p, {3.4, -0.75, 7.0}, {2.0, 1.1, 4.0});
      const double crow = region(p, {5.5, 0.7, 5.4}, {1.2, 1.6, 3.0});
      return Vec3(Vec3(0.0, 0.25, 0.1) * bunch + Vec3(-0.15, 0.0, 0.0) * crow);
    });
    addPosePair("eyeSquint", squint);
  }
  addPosePair("cheekPuff", skinField([&](int v, const Vec3& p) {
                const double w = region(p, {3.7, -5.0, 6.5}, {2.4, 2.5, 4.0});
                return Vec3(0.85 * w * normals_.row(v).transpose() + Vec3(0.15, 0.0, 0.0) * w);
              }));
  addPosePair("cheekSquint", skinField([&](int v, const Vec3& p) {
                const double w = region(p, {4.5, -1.4, 6.0}, {2.2, 1.5, 4.0});
                return Vec3(Vec3(0.05, 0.45, 0.15) * w);
              }));
  addPosePair(
      "noseSneer", skinField([&](int v, const Vec3& p) {
        const double wing = region(p, {1.2, -2.6, 9.0}, {1.3, 2.0, 3.0});
        const double fold = region(p, {2.0, -3.8, 8.0}, {1.0, 1.3, 3.0});
        const double bridge = region(p, {0.55, -0.4, 9.5}, {0.8, 1.2, 2.0});
        return Vec3(Vec3(0.05, 0.45, 0.05) * wing + Vec3(0.1, 0.3, 0.1) * fold + Vec3(-0.03, 0.12, -0.08) * bridge);
      }));
  // Mouth corners: smile up/back/out, frown down, stretch out/down, dimple back. Both lips at a corner share
  // positions, so the mouth stays closed.
  addPosePair("mouthSmile", skinField([&](int v, const Vec3& p) {
                const double w = region(p, C + Vec3(0.3, 0.3, 0.0), {2.4, 2.1, 4.0});
                const double apple = region(p, {3.5, -3.1, 7.0}, {2.0, 1.8, 4.0});
                return Vec3(Vec3(0.45, 0.72, -0.5) * w + Vec3(0.1, 0.3, 0.25) * apple);
              }));
  addPosePair("mouthFrown", skinField([&](int v, const Vec3& p) {
                const double w = region(p, C + Vec3(0.1, -0.6, 0.0), {2.0, 2.2, 4.0});
                return Vec3(Vec3(0.1, -0.55, -0.05) * w);
              }));
  addPosePair("mouthStretch", skinField([&](int v, const Vec3& p) {
                const double w = region(p, C + Vec3(0.6, -0.5, 0.0), {2.4, 2.3, 4.0});
                const double lower = region(p, {1.5, ym - 0.6, zf}, {1.4, 1.2, 4.0}) * lowerSide_[v];
                return Vec3(Vec3(0.65, -0.3, -0.3) * w + Vec3(0.0, -0.22, 0.0) * lower);
              }));
  addPosePair("mouthDimple", skinField([&](int v, const Vec3& p) {
                const double w = region(p, C + Vec3(0.2, 0.0, 0.0), {1.8, 1.6, 4.0});
                const double dimple = region(p, C + Vec3(1.0, 0.1, -0.3), {0.6, 0.8, 3.0});
                return Vec3(Vec3(0.25, 0.05, -0.45) * w - 0.25 * dimple * normals_.row(v).transpose());
              }));
  // Lips apart at one side: only the upper (lower) side of the lip line moves.
  addPosePair("mouthUpperUp", skinField([&](int v, const Vec3& p) {
                const double w = region(p, {1.2, ym + 0.35, zf}, {1.5, 1.7, 4.0}) * (1.0 - lowerSide_[v]);
                return Vec3(Vec3(0.0, 0.55, 0.1) * w);
              }));
  addPosePair("mouthLowerDown", skinField([&](int v, const Vec3& p) {
                const double w = region(p, {1.2, ym - 0.45, zf}, {1.5, 1.7, 4.0}) * lowerSide_[v];
                return Vec3(Vec3(0.0, -0.5, 0.05) * w);
              }));
  // Press: the lips thin towards the seam (which itself stays, so they never cross) and flatten.
  addPosePair("mouthPress", skinField([&](int v, const Vec3& p) {
                const double w = region(p, {1.3, ym, zf}, {1.7, 1.9, 4.0});
                const double squeeze = std::max(-1.0, std::min(1.0, dv(v) / 1.0));
                return Vec3(Vec3(0.0, -0.3 * squeeze, -0.14) * w);
              }));

  // Jaw: rotation about the hinge, sideways and forward shifts.
  const Eigen::MatrixXd jawOpen = symmetrised(jawRotation(L_.jawOpenDegrees, jawWeight_));
  addPose("jawOpen", jawOpen);
  {
    // The jaw swings about the left condyle (the working side stays put, the right side of the jaw comes forward),
    // so jawLeft is not just the negative of jawRight.
    const Vec3 pivot(5.5, 0.0, L_.jawHinge.z());
    const double angle = 0.75 / std::hypot(pivot.x(), lipCentre_.z() - pivot.z());  // the chin moves ~0.75 cm
    const Eigen::MatrixXd left = field([&](int v) {
      if (jawWeight_[v] == 0.0) return Vec3(Vec3::Zero());
      const Vec3 p = vertex(v);
      const double a = jawWeight_[v] * angle, x = p.x() - pivot.x(), z = p.z() - pivot.z();  // chin towards +x
      return Vec3(pivot.x() + x * std::cos(a) + z * std::sin(a) - p.x(), 0.0,
                  pivot.z() - x * std::sin(a) + z * std::cos(a) - p.z());
    });
    addPose("jawLeft", left);
    addPose("jawRight", mirrored(left));
  }
  // Protrusion: the condyles slide forward and down the joint's slope, which also opens the jaw a little.
  addPose("jawForward", symmetrised(Eigen::MatrixXd(jawRotation(3.0, jawWeight_) + field([&](int v) {
                                                      return Vec3(Vec3(0.0, -0.35, 0.6) * jawWeight_[v]);
                                                    }))));
  {
    // ARKit's mouthClose is "closure of the lips independent of jaw position": at equal weight it cancels the lip
    // separation of jawOpen (the lower lip returns to the upper one while the jaw stays open). On its own it pushes
    // the lower lip up into the upper one, as in other ARKit-style rigs; drive it together with jawOpen.
    Eigen::MatrixXd close = -jawOpen;
    for (int v = 0; v < N.rows(); ++v) {
      double band = 0.0;
      if (isSkin(v) && info_[v].row >= 0)
        band = (1.0 - smoothstep(0.0, 2.0, std::max(0.0, -dv(v)))) *
               (1.0 - smoothstep(1.0, 1.6, std::abs(mouthU(info_[v]))));
      close.row(v) *= band;
    }
    addPose("mouthClose", symmetrised(close));
  }
  auto mouthRegion = [&](const Vec3& p, double rx, double ry) {
    return regionPlateau(p, {0.0, ym, zf}, {rx, ry, 6.0}, 0.55);
  };
  addPose("mouthPucker", symmetrised(skinField([&](int v, const Vec3& p) {
            const double w = mouthRegion(p, 3.3, 2.3);
            const double cx = std::max(-1.0, std::min(1.0, p.x() / 2.4));
            return Vec3(Vec3(-0.45 * cx, 0.0, 0.45 + 0.2 * lipBand(v, 1.2)) * w);
          })));
  addPose("mouthFunnel", symmetrised(skinField([&](int v, const Vec3& p) {
            const double w = mouthRegion(p, 3.3, 2.5);
            const double cx = std::max(-1.0, std::min(1.0, p.x() / 2.4));
            const double u = info_[v].row >= 0 ? std::min(1.0, std::abs(mouthU(info_[v]))) : 1.0;
            const double open = 0.32 * std::sqrt(1.0 - u * u) * (1.0 - smoothstep(0.0, 1.6, std::abs(dv(v)))) *
                                (1.0 - 2.0 * lowerSide_[v]);
            return Vec3(Vec3(-0.22 * cx, open, 0.4) * w);
          })));
  {
    // The lips slide to the left along the curve of the face and bunch up the left cheek; the right corner is
    // stretched flat. The bunching keeps mouthLeft from being the exact negative of mouthRight.
    const Eigen::MatrixXd left = skinField([&](int v, const Vec3& p) {
      const double w = mouthRegion(p, 3.7, 2.5);
      const double bunch = region(p, C + Vec3(0.9, 0.2, 0.0), {2.0, 2.0, 4.0});
      const double stretch = region(p, Vec3(-C.x(), C.y(), C.z()), {1.4, 1.4, 4.0});
      return Vec3(Vec3(0.7, 0.0, -0.14 * p.x()) * w + Vec3(0.15, 0.3, 0.45) * bunch + Vec3(0.0, 0.0, -0.15) * stretch);
    });
    addPose("mouthLeft", left);
    addPose("mouthRight", mirrored(left));
  }
  addPose("mouthRollLower", symmetrised(skinField([&](int v, const Vec3& p) {
            const double w = lipBand(v, 1.4) * lowerSide_[v];
            return Vec3(Vec3(0.0, 0.06, -0.45) * w);
          })));
  addPose("mouthRollUpper", symmetrised(skinField([&](int v, const Vec3& p) {
            const double w = lipBand(v, 1.3) * (1.0 - lowerSide_[v]);
            return Vec3(Vec3(0.0, -0.06, -0.45) * w);
          })));
  addPose("mouthShrugLower", symmetrised(skinField([&](int v, const Vec3& p) {
            const double w = region(p, {0.0, ym - 2.0, zf}, {2.7, 2.4, 5.0}) * lowerSide_[v];
            return Vec3(Vec3(0.0, 0.4 * smoothstep(0.0, 1.0, -dv(v)), 0.25) * w);
          })));
  addPose("mouthShrugUpper", symmetrised(skinField([&](int v, const Vec3& p) {
            const double w = region(p, {0.0, ym + 0.8, zf}, {2.7, 1.7, 5.0}) * (1.0 - lowerSide_[v]);
            return Vec3(Vec3(0.0, 0.05 + 0.25 * smoothstep(0.0, 0.8, dv(v)), 0.3) * w);
          })));
}

Rig DemoBuilder::build() {
  makeGrid();
  makeSkinTopology();
  rawSkin_ = skinPositions(LidState{}, LidState{});
  neutral_ = rawSkin_;
  normals_ = Eigen::MatrixXd::Zero(skinCount_, 3);
  for (int v = 0; v < skinCount_; ++v) normals_.row(v) = sdfNormal(L_, neutral_.row(v).transpose()).transpose();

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
  computeWeights();
  makePoses();

  Rig rig;
  rig.source = "demo";
  rig.neutralName = "neutral";
  rig.neutral = neutral_ * opt_.scale;
  rig.poseNames = poseNames_;
  for (auto& d : deltas_) rig.deltas.push_back(d * opt_.scale);
  rig.faceOffsets = faceOffsets_;
  rig.faceIndices = faceIndices_;
  return rig;
}

}  // namespace

Rig makeDemoRig(const DemoRigOptions& options) {
  return DemoBuilder(options).build();
}

// ---- Performance ---------------------------------------------------------------------------------------------------

namespace {

/// One expression event of the script: attack from `start`, hold, release, all in seconds; `peak` in [0, 1].
struct Event {
  const char* pose;
  double start, attack, hold, release, peak;
};

double envelope(const Event& e, double t) {
  const double a = e.start, b = a + e.attack, c = b + e.hold, d = c + e.release;
  if (t <= a || t >= d) return 0.0;
  if (t < b) return e.peak * smoothstep(a, b, t);
  if (t <= c) return e.peak;
  return e.peak * (1.0 - smoothstep(c, d, t));
}

constexpr double kScriptSeconds = 10.5;

/// The script. Talking is a train of overlapping syllables (jaw plus a mouth shape); moods and gestures ride on top.
std::vector<Event> performanceScript() {
  std::vector<Event> ev;
  // Syllables: time, jaw opening and the mouth shape that goes with it ("" for a plain open vowel).
  struct Syllable {
    double t, jaw;
    const char* shapeA;
    const char* shapeB;
    double shapeWeight;
  };
  const Syllable talk[] = {
      {0.30, 0.35, "mouthLowerDown_L", "mouthLowerDown_R", 0.4},
      {0.52, 0.15, "mouthClose", "mouthPress_L", 0.15},
      {0.74, 0.45, "mouthUpperUp_L", "mouthUpperUp_R", 0.35},
      {0.98, 0.25, "mouthFunnel", "", 0.6},
      {1.22, 0.20, "mouthRollLower", "", 0.6},
      {1.44, 0.30, "mouthPucker", "", 0.7},
      {1.70, 0.40, "mouthStretch_L", "mouthStretch_R", 0.45},
      {1.92, 0.20, "mouthShrugUpper", "", 0.5},
      {2.16, 0.50, "mouthUpperUp_R", "mouthLowerDown_L", 0.4},
      {2.40, 0.30, "mouthLowerDown_R", "", 0.5},
      {2.62, 0.12, "mouthPress_L", "mouthPress_R", 0.6},
      {2.88, 0.35, "mouthRollUpper", "", 0.5},
      {3.10, 0.20, "mouthShrugLower", "", 0.5},
      // second talking passage, worried
      {6.10, 0.30, "mouthStretch_L", "mouthStretch_R", 0.3},
      {6.33, 0.45, "mouthLowerDown_L", "", 0.35},
      {6.56, 0.2, "mouthClose", "", 0.2},
      {6.79, 0.40, "mouthFunnel", "", 0.4},
      {7.02, 0.25, "mouthPucker", "", 0.5},
      {7.25, 0.50, "mouthUpperUp_L", "mouthUpperUp_R", 0.3},
      {7.48, 0.20, "mouthRollLower", "", 0.4},
      {7.71, 0.35, "mouthStretch_R", "", 0.4},
      {7.94, 0.15, "mouthPress_R", "mouthPress_L", 0.5},
      {8.17, 0.40, "mouthLowerDown_R", "", 0.4},
      {8.40, 0.20, "mouthShrugLower", "", 0.4},
  };
  for (const auto& s : talk) {
    ev.push_back({"jawOpen", s.t - 0.06, 0.09, 0.04, 0.12, s.jaw});
    if (std::string(s.shapeA) == "mouthClose")  // lips sealed: exactly as much as the jaw opens, same timing
      ev.push_back({s.shapeA, s.t - 0.06, 0.09, 0.04, 0.12, s.jaw});
    else if (*s.shapeA)
      ev.push_back({s.shapeA, s.t - 0.08, 0.1, 0.05, 0.12, s.shapeWeight});
    if (*s.shapeB) ev.push_back({s.shapeB, s.t - 0.08, 0.1, 0.05, 0.12, 0.8 * s.shapeWeight});
  }
  const Event gestures[] = {
      // Talking 1: emphasis with the brows, a sideways jaw, a blink.
      {"browInnerUp_L", 0.55, 0.25, 0.5, 0.35, 0.5},
      {"browInnerUp_R", 0.58, 0.25, 0.5, 0.35, 0.45},
      {"eyeBlink_L", 1.10, 0.07, 0.04, 0.12, 1.0},
      {"eyeBlink_R", 1.10, 0.07, 0.04, 0.12, 1.0},
      {"browOuterUp_L", 1.95, 0.2, 0.4, 0.3, 0.45},
      {"browOuterUp_R", 1.95, 0.2, 0.4, 0.3, 0.35},
      {"jawLeft", 2.3, 0.25, 0.3, 0.25, 0.35},
      {"mouthLeft", 2.35, 0.25, 0.3, 0.25, 0.4},
      // An asymmetric smile that builds, with a blink, a dimple and a wink.
      {"mouthSmile_L", 3.35, 0.45, 1.0, 0.4, 0.9},
      {"mouthSmile_R", 3.45, 0.45, 0.8, 0.45, 0.65},
      {"cheekSquint_L", 3.5, 0.4, 0.9, 0.4, 0.6},
      {"eyeSquint_L", 3.55, 0.4, 0.8, 0.4, 0.35},
      {"eyeBlink_L", 3.90, 0.07, 0.04, 0.12, 0.95},
      {"eyeBlink_R", 3.90, 0.07, 0.04, 0.12, 0.95},
      {"mouthDimple_L", 4.05, 0.3, 0.4, 0.3, 0.45},
      {"eyeBlink_L", 4.45, 0.12, 0.2, 0.2, 1.0},  // wink
      // Skeptical: one brow down, the other up, a one-sided sneer and frown.
      {"browDown_R", 5.1, 0.3, 0.5, 0.35, 0.7},
      {"browOuterUp_L", 5.1, 0.3, 0.5, 0.35, 0.8},
      {"noseSneer_L", 5.2, 0.25, 0.35, 0.3, 0.6},
      {"mouthUpperUp_L", 5.25, 0.25, 0.3, 0.3, 0.3},
      {"mouthFrown_R", 5.15, 0.3, 0.4, 0.35, 0.45},
      {"cheekSquint_R", 5.2, 0.3, 0.4, 0.3, 0.35},
      {"eyeSquint_R", 5.2, 0.3, 0.4, 0.3, 0.3},
      // Talking 2: worried, then frowning in concentration; a sideways and a forward jaw, a blink.
      {"browInnerUp_L", 6.0, 0.35, 1.0, 0.4, 0.7},
      {"browInnerUp_R", 6.0, 0.35, 1.0, 0.4, 0.7},
      {"mouthFrown_L", 6.2, 0.3, 0.8, 0.35, 0.5},
      {"mouthFrown_R", 6.2, 0.3, 0.8, 0.35, 0.45},
      {"jawRight", 6.85, 0.25, 0.3, 0.25, 0.35},
      {"mouthRight", 6.95, 0.25, 0.3, 0.25, 0.4},
      {"eyeBlink_L", 7.2, 0.07, 0.04, 0.12, 1.0},
      {"eyeBlink_R", 7.2, 0.07, 0.04, 0.12, 1.0},
      {"mouthDimple_R", 7.35, 0.25, 0.3, 0.25, 0.35},
      {"browDown_L", 7.6, 0.3, 0.5, 0.3, 0.5},
      {"browDown_R", 7.6, 0.3, 0.5, 0.3, 0.45},
      {"noseSneer_R", 7.95, 0.2, 0.2, 0.25, 0.4},
      {"jawForward", 7.9, 0.2, 0.25, 0.25, 0.4},
      // Surprise, then a blow-out with puffed cheeks, a last blink and back to neutral.
      {"eyeWide_L", 8.65, 0.15, 0.55, 0.35, 0.9},
      {"eyeWide_R", 8.65, 0.15, 0.55, 0.35, 0.85},
      {"browInnerUp_L", 8.65, 0.15, 0.55, 0.35, 0.9},
      {"browInnerUp_R", 8.65, 0.15, 0.55, 0.35, 0.9},
      {"browOuterUp_L", 8.65, 0.15, 0.55, 0.35, 0.85},
      {"browOuterUp_R", 8.65, 0.15, 0.55, 0.35, 0.9},
      {"jawOpen", 8.7, 0.15, 0.45, 0.35, 0.6},
      {"cheekPuff_L", 9.5, 0.2, 0.3, 0.25, 0.85},
      {"cheekPuff_R", 9.5, 0.2, 0.3, 0.25, 0.8},
      {"mouthPucker", 9.5, 0.2, 0.3, 0.25, 0.35},
      {"eyeBlink_L", 10.1, 0.07, 0.04, 0.12, 1.0},
      {"eyeBlink_R", 10.1, 0.07, 0.04, 0.12, 1.0},
  };

  for (const auto& g : gestures) ev.push_back(g);
  return ev;
}

std::string mirrorName(const std::string& name) {
  auto endsWith = [&](const std::string& s) {
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (endsWith("_L")) return name.substr(0, name.size() - 2) + "_R";
  if (endsWith("_R")) return name.substr(0, name.size() - 2) + "_L";
  if (endsWith("Left")) return name.substr(0, name.size() - 4) + "Right";
  if (endsWith("Right")) return name.substr(0, name.size() - 5) + "Left";
  return name;
}

}  // namespace

Eigen::MatrixXd makeDemoPerformance(const Rig& rig, int frames, double fps, int leadIn) {
  if (frames <= 0) return {};
  const int poses = rig.numPoses();
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(frames, poses);
  if (fps <= 0.0) fps = 60.0;
  leadIn = std::max(0, std::min(leadIn, frames));
  const std::vector<Event> script = performanceScript();
  // Resolve each event's pose once for the plain and the mirrored pass.
  std::vector<int> plain(script.size()), flipped(script.size());
  for (size_t e = 0; e < script.size(); ++e) {
    plain[e] = rig.poseIndex(script[e].pose);
    flipped[e] = rig.poseIndex(mirrorName(script[e].pose));
  }
  const double available = (frames - leadIn) / fps;
  const double speed = available > 0.0 && available < kScriptSeconds ? kScriptSeconds / available : 1.0;
  // Events on one pose combine like independent probabilities: 1 - prod(1 - w_i) stays in [0, 1] and is smooth.
  Eigen::VectorXd keep(poses);
  for (int f = leadIn; f < frames; ++f) {
    const double t = (f - leadIn) / fps * speed;
    const int pass = static_cast<int>(std::floor(t / kScriptSeconds));
    const double local = t - pass * kScriptSeconds;
    const bool mirror = (pass % 2) == 1;
    keep.setOnes();
    for (size_t e = 0; e < script.size(); ++e) {
      const int p = mirror ? flipped[e] : plain[e];
      if (p < 0) continue;
      const double value = envelope(script[e], local);
      if (value > 0.0) keep[p] *= 1.0 - clamp01(value);
    }
    for (int p = 0; p < poses; ++p) w(f, p) = clamp01(1.0 - keep[p]);
  }
  return w;
}

}  // namespace blendmap::core
