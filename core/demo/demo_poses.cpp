#include "core/demo/demo_poses.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>

#include "core/demo/falloff.h"

namespace blendmap::core::demo {

namespace {

using Vec3 = Eigen::Vector3d;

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

/// Builds the poses one after the other; holds the per-vertex jaw weights they share.
class PoseBuilder {
 public:
  PoseBuilder(const HeadMesh& mesh, double strength)
      : mesh_(mesh),
        strength_(strength),
        L_(mesh.layout()),
        info_(mesh.info()),
        neutral_(mesh.neutral()),
        normals_(mesh.normals()),
        rawSkin_(mesh.rawSkin()),
        skinCount_(mesh.skinCount()),
        cols_(mesh.columns()),
        mouthRow_(mesh.mouthRow()),
        mouthCorner_(mesh.mouthCorner()),
        lipCentre_(mesh.lipCentre()) {}

  DemoPoses build() {
    computeWeights();
    makePoses();
    return std::move(poses_);
  }

 private:
  void computeWeights();
  Eigen::MatrixXd field(const std::function<Vec3(int)>& f) const;
  Eigen::MatrixXd lidPose(const LidState& lids) const;  // left eye only
  Eigen::MatrixXd jawRotation(double degrees, const std::vector<double>& weight) const;
  void addPosePair(const std::string& base, const Eigen::MatrixXd& left);
  void addPose(const std::string& name, const Eigen::MatrixXd& delta);
  void makePoses();

  const HeadMesh& mesh_;
  double strength_;
  const HeadLayout& L_;
  const std::vector<HeadVertex>& info_;
  const Eigen::MatrixXd& neutral_;
  const Eigen::MatrixXd& normals_;
  const Eigen::MatrixXd& rawSkin_;
  int skinCount_, cols_, mouthRow_;
  Vec3 mouthCorner_, lipCentre_;   // neutral, left side
  std::vector<double> lowerSide_;  // 1 on the jaw side of the lip line, 0 above, smooth beyond the mouth corners
  std::vector<double> jawWeight_;  // how much of the jaw motion each vertex follows
  DemoPoses poses_;
};

Eigen::MatrixXd PoseBuilder::field(const std::function<Vec3(int)>& f) const {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(neutral_.rows(), 3);
  for (int v = 0; v < neutral_.rows(); ++v) d.row(v) = f(v).transpose();
  return d;
}

Eigen::MatrixXd PoseBuilder::lidPose(const LidState& lids) const {
  // Differences against the unsymmetrised skin, so that everything the lids do not move is exactly zero.
  const Eigen::MatrixXd skin = mesh_.skinPositions(lids, LidState{});
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(neutral_.rows(), 3);
  for (int v = 0; v < skinCount_; ++v)
    if (info_[v].theta > 0.0) d.row(v) = skin.row(v) - rawSkin_.row(v);
  return d;
}

Eigen::MatrixXd PoseBuilder::jawRotation(double degrees, const std::vector<double>& weight) const {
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

void PoseBuilder::computeWeights() {
  const int n = static_cast<int>(neutral_.rows());
  lowerSide_.assign(n, 0.0);
  jawWeight_.assign(n, 0.0);
  const Vec3& h = L_.jawHinge;
  auto hingeAngle = [&](const Vec3& p) { return std::atan2(p.y() - h.y(), p.z() - h.z()); };
  const double seamAngle = hingeAngle(lipCentre_);
  // Per column, the hinge angle of the lip line's row: the jaw boundary follows that row across the cheek (rising a
  // little towards the ear) instead of a plane, which would pass above the receding mouth corners.
  std::vector<double> rowAngle(cols_);
  for (int i = 0; i < cols_; ++i) rowAngle[i] = hingeAngle(mesh_.vertex(mesh_.skinIndex(i, mouthRow_)));
  for (int v = 0; v < n; ++v) {
    const HeadVertex& vi = info_[v];
    const Vec3 p = mesh_.vertex(v);
    double side = 0.0;
    double w = 1.0;
    if (vi.part == HeadPart::TeethLower) {
      side = 1.0;
    } else if (vi.part == HeadPart::MouthBag) {
      side = smoothstep(lipCentre_.y() + 0.4, lipCentre_.y() - 1.3, p.y());
    } else if (vi.part == HeadPart::Skin) {
      // Inside the mouth the lip line is a hard edge (the slit); beyond the corners the jaw's share of the skin
      // fades over a band that widens towards the ear, so the cheek stretches.
      const double au = vi.row >= 0 ? std::abs(mesh_.mouthU(vi)) : 0.0;
      const double dv = vi.row >= 0 ? mesh_.mouthDv(vi) : -10.0;
      if (vi.row >= 0 && au < 1.0 - 1e-9 && std::abs(dv) < 4.0) {
        side = mesh_.belowLip(vi) ? 1.0 : 0.0;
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

void PoseBuilder::addPose(const std::string& name, const Eigen::MatrixXd& delta) {
  poses_.names.push_back(name);
  poses_.deltas.push_back(delta * strength_);
}

void PoseBuilder::addPosePair(const std::string& base, const Eigen::MatrixXd& left) {
  addPose(base + "_L", left);
  addPose(base + "_R", mesh_.mirrored(left));
}

void PoseBuilder::makePoses() {
  const Eigen::MatrixXd& N = neutral_;
  auto pos = [&](int v) { return Vec3(N.row(v).transpose()); };
  auto isSkin = [&](int v) { return info_[v].part == HeadPart::Skin; };
  auto skinField = [&](const std::function<Vec3(int, const Vec3&)>& f) {
    return field([&](int v) { return isSkin(v) ? f(v, pos(v)) : Vec3::Zero(); });
  };
  const Vec3 C = mouthCorner_;
  const double ym = lipCentre_.y();
  const double zf = lipCentre_.z();
  // Lip band: 1 on the lips near the seam, 0 beyond the corners and away from the mouth.
  auto lipBand = [&](int v, double reach) {
    const HeadVertex& vi = info_[v];
    if (vi.row < 0) return 0.0;
    return (1.0 - smoothstep(0.6, 1.2, std::abs(mesh_.mouthU(vi)))) *
           (1.0 - smoothstep(0.0, reach, std::abs(mesh_.mouthDv(vi))));
  };
  auto dv = [&](int v) { return info_[v].row >= 0 ? mesh_.mouthDv(info_[v]) : 0.0; };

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
  const Eigen::MatrixXd jawOpen = mesh_.symmetrised(jawRotation(L_.jawOpenDegrees, jawWeight_));
  addPose("jawOpen", jawOpen);
  {
    // The jaw swings about the left condyle (the working side stays put, the right side of the jaw comes forward),
    // so jawLeft is not just the negative of jawRight.
    const Vec3 pivot(5.5, 0.0, L_.jawHinge.z());
    const double angle = 0.75 / std::hypot(pivot.x(), lipCentre_.z() - pivot.z());  // the chin moves ~0.75 cm
    const Eigen::MatrixXd left = field([&](int v) {
      if (jawWeight_[v] == 0.0) return Vec3(Vec3::Zero());
      const Vec3 p = mesh_.vertex(v);
      const double a = jawWeight_[v] * angle, x = p.x() - pivot.x(), z = p.z() - pivot.z();  // chin towards +x
      return Vec3(pivot.x() + x * std::cos(a) + z * std::sin(a) - p.x(), 0.0,
                  pivot.z() - x * std::sin(a) + z * std::cos(a) - p.z());
    });
    addPose("jawLeft", left);
    addPose("jawRight", mesh_.mirrored(left));
  }
  // Protrusion: the condyles slide forward and down the joint's slope, which also opens the jaw a little.
  addPose("jawForward", mesh_.symmetrised(Eigen::MatrixXd(jawRotation(3.0, jawWeight_) + field([&](int v) {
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
               (1.0 - smoothstep(1.0, 1.6, std::abs(mesh_.mouthU(info_[v]))));
      close.row(v) *= band;
    }
    addPose("mouthClose", mesh_.symmetrised(close));
  }
  auto mouthRegion = [&](const Vec3& p, double rx, double ry) {
    return regionPlateau(p, {0.0, ym, zf}, {rx, ry, 6.0}, 0.55);
  };
  addPose("mouthPucker", mesh_.symmetrised(skinField([&](int v, const Vec3& p) {
    const double w = mouthRegion(p, 3.3, 2.3);
    const double cx = std::max(-1.0, std::min(1.0, p.x() / 2.4));
    return Vec3(Vec3(-0.45 * cx, 0.0, 0.45 + 0.2 * lipBand(v, 1.2)) * w);
  })));
  addPose("mouthFunnel", mesh_.symmetrised(skinField([&](int v, const Vec3& p) {
    const double w = mouthRegion(p, 3.3, 2.5);
    const double cx = std::max(-1.0, std::min(1.0, p.x() / 2.4));
    const double u = info_[v].row >= 0 ? std::min(1.0, std::abs(mesh_.mouthU(info_[v]))) : 1.0;
    const double open =
        0.32 * std::sqrt(1.0 - u * u) * (1.0 - smoothstep(0.0, 1.6, std::abs(dv(v)))) * (1.0 - 2.0 * lowerSide_[v]);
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
    addPose("mouthRight", mesh_.mirrored(left));
  }
  addPose("mouthRollLower", mesh_.symmetrised(skinField([&](int v, const Vec3& p) {
    const double w = lipBand(v, 1.4) * lowerSide_[v];
    return Vec3(Vec3(0.0, 0.06, -0.45) * w);
  })));
  addPose("mouthRollUpper", mesh_.symmetrised(skinField([&](int v, const Vec3& p) {
    const double w = lipBand(v, 1.3) * (1.0 - lowerSide_[v]);
    return Vec3(Vec3(0.0, -0.06, -0.45) * w);
  })));
  addPose("mouthShrugLower", mesh_.symmetrised(skinField([&](int v, const Vec3& p) {
    const double w = region(p, {0.0, ym - 2.0, zf}, {2.7, 2.4, 5.0}) * lowerSide_[v];
    return Vec3(Vec3(0.0, 0.4 * smoothstep(0.0, 1.0, -dv(v)), 0.25) * w);
  })));
  addPose("mouthShrugUpper", mesh_.symmetrised(skinField([&](int v, const Vec3& p) {
    const double w = region(p, {0.0, ym + 0.8, zf}, {2.7, 1.7, 5.0}) * (1.0 - lowerSide_[v]);
    return Vec3(Vec3(0.0, 0.05 + 0.25 * smoothstep(0.0, 0.8, dv(v)), 0.3) * w);
  })));
}

}  // namespace

DemoPoses makeDemoPoses(const HeadMesh& mesh, double strength) {
  return PoseBuilder(mesh, strength).build();
}

}  // namespace blendmap::core::demo
