#pragma once
// The demo head as a mesh: a latitude/longitude grid of rays cast from a point C inside the skull onto the implicit
// head (head_sdf.h), plus eyeballs, two rows of teeth and an open mouth bag as separate mesh components.
//
// Rows and columns of the skin grid are spaced by a density that is high over the face and low over the back of the
// head. Features that must line up exactly with the mesh are cut in grid space rather than in the implicit: the mouth
// and the two eye openings are stretches of one grid row whose vertices (between two corner columns) are duplicated,
// a slit, so the upper and the lower lip (lid) are separate edges of the surface. The eye slits are opened by sliding
// the lid rows along the surface (a warp of the ray elevation) over a lid shell that wraps the eyeball; the poses
// blink, widen and squint with the same warp at other lid openings (skinPositions), so the lids slide over the eye
// instead of cutting through it. Lips, lid margins and the lid crease are offsets along the surface normal, computed
// from grid coordinates so that they travel with their vertices.
//
// Symmetry is enforced rather than hoped for: the grid columns are mirror pairs, every vertex knows its mirror image
// (x -> -x) and the neutral is averaged with its mirror, so floating-point asymmetry in libm cannot leak in.

#include <Eigen/Core>
#include <initializer_list>
#include <vector>

#include "core/demo/head_sdf.h"

namespace blendmap::core::demo {

/// Resolution and parts of the demo head mesh (the mesh half of DemoRigOptions, demo_rig.h).
struct HeadMeshOptions {
  /// Vertices around the head on each ring of the skin grid. Rounded up to an even number (the grid needs a column
  /// on the mid-sagittal plane at the front and at the back) and clamped to at least 48 so the eyes and the mouth
  /// keep enough columns to be cut.
  int skinColumns = 76;
  /// Rings of the skin grid from the bottom of the neck to the crown (the two poles come on top). Clamped to at least
  /// 40. Columns and rings are spaced densely over the face and sparsely over the back of the head.
  int skinRings = 56;
  /// Rings of each eyeball sphere between its two poles (the front pole is the pupil). At least 6.
  int eyeRings = 10;
  /// Segments around each eyeball ring; rounded up to an even number for mirror symmetry, at least 8.
  int eyeSegments = 16;
  /// Adds the teeth rows and the mouth bag, so that an open mouth shows a mouth rather than the inside of the back of
  /// the head. Turn off for a skin-and-eyes-only rig.
  bool mouthInterior = true;
  /// Adds the eyeballs (closed spheres behind the eyelids). Turn off for a skin-only rig with open eye holes.
  bool eyeballs = true;
};

/// Which component of the head a vertex belongs to.
enum class HeadPart { Skin, EyeLeft, EyeRight, TeethUpper, TeethLower, MouthBag };

/// Per-vertex bookkeeping that the poses use to place their fields.
struct HeadVertex {
  HeadPart part = HeadPart::Skin;
  int mirror = -1;                ///< index of the mirror-image vertex (x -> -x)
  int row = -1;                   ///< skin grid row (-1 for the poles and other parts)
  int col = -1;                   ///< skin grid column
  bool lowerCopy = false;         ///< the lower-side duplicate of a slit vertex
  double theta = 0.0, phi = 0.0;  ///< unwarped ray angles of skin vertices, radians
};

/// Lid opening of one eye: multiples of the neutral upper and lower lid heights. A negative upper value puts the
/// upper margin below the slit, on the lower lid's profile, so that upper = -lower closes the eye exactly.
struct LidState {
  double upper = 1.0;
  double lower = 1.0;
};

/// One eye opening: a slit along grid row `row` between two corner columns.
struct EyeSlit {
  int row = 0;
  int innerCol = 0, outerCol = 0;  ///< grid columns of the two corners (shared by both lids)
  double thetaInner = 0.0, thetaOuter = 0.0;
  double radius = 8.0;  ///< distance from C to the pupil: converts cm on the surface to ray angle
};

/// The neutral demo head, built by the constructor: vertices (skin first, then eyeballs, teeth and mouth bag), faces
/// (quads, with triangle fans at the poles of sphere-like parts), per-vertex bookkeeping and the grid coordinates of
/// the mouth and the eyes. Deterministic: the same options always give a bit-identical mesh.
class HeadMesh {
 public:
  explicit HeadMesh(const HeadMeshOptions& options);

  const HeadLayout& layout() const { return L_; }
  /// #V by 3, exactly mirror-symmetric, centimetres.
  const Eigen::MatrixXd& neutral() const { return neutral_; }
  Eigen::Vector3d vertex(int i) const { return neutral_.row(i).transpose(); }
  /// #V by 3: the implicit's normal at each skin vertex (before symmetrisation), zero on the other parts.
  const Eigen::MatrixXd& normals() const { return normals_; }
  /// skinCount() by 3: the skin before symmetrisation, the reference that pose differences are taken against.
  const Eigen::MatrixXd& rawSkin() const { return rawSkin_; }
  const std::vector<HeadVertex>& info() const { return info_; }
  /// Skin vertices come first: the grid, the two poles, then the lower copies of the slit vertices.
  int skinCount() const { return skinCount_; }
  const std::vector<int>& faceOffsets() const { return faceOffsets_; }
  const std::vector<int>& faceIndices() const { return faceIndices_; }

  int columns() const { return cols_; }
  int mouthRow() const { return mouthRow_; }
  int skinIndex(int col, int row) const { return row * cols_ + col; }
  /// The +x mouth corner vertex and the middle of the lip line, before symmetrisation.
  const Eigen::Vector3d& mouthCorner() const { return mouthCorner_; }
  const Eigen::Vector3d& lipCentre() const { return lipCentre_; }

  /// Position across the mouth: 0 in the middle, +-1 at the corners (skin grid vertices only).
  double mouthU(const HeadVertex& vi) const { return vi.theta / mouthCornerTheta_; }
  /// Height above the lip line along the surface, cm (skin grid vertices only).
  double mouthDv(const HeadVertex& vi) const { return (vi.phi - mouthPhi_) * mouthRadius_; }
  /// On the jaw side of the lip line (the lower lip's copies of the slit count as below).
  bool belowLip(const HeadVertex& vi) const {
    return vi.row >= 0 && (vi.row < mouthRow_ || (vi.row == mouthRow_ && vi.lowerCopy));
  }

  /// The skin (skinCount() by 3, unsymmetrised) with the two eyes' lids at other openings.
  Eigen::MatrixXd skinPositions(const LidState& left, const LidState& right) const;
  /// The mirror image of a per-vertex field (#V by 3): row v becomes the mirror row with x negated.
  Eigen::MatrixXd mirrored(const Eigen::MatrixXd& field) const;
  /// The exactly mirror-symmetric average of a field and its mirror image (x is 0 on vertices that are their own
  /// mirror).
  Eigen::MatrixXd symmetrised(const Eigen::MatrixXd& field) const;

 private:
  void makeGrid();
  void makeSkinTopology();
  int mirrorCol(int col) const { return (cols_ - col) % cols_; }
  Eigen::Vector3d skinPosition(int v, const LidState& left, const LidState& right) const;
  double lidShift(const HeadVertex& vi, const EyeSlit& eye, bool leftEye, const LidState& lids) const;
  double featureOffset(const HeadVertex& vi) const;
  double mouthShift(const HeadVertex& vi) const;
  double eyeU(const HeadVertex& vi, const EyeSlit& eye, bool leftEye) const;
  void addEyeballs();
  void addTeeth();
  void addMouthBag();
  void appendVertices(const std::vector<Eigen::Vector3d>& points);
  void addQuad(int a, int b, int c, int d) { addFace({a, b, c, d}); }
  void addFace(std::initializer_list<int> ids) {
    for (int id : ids) faceIndices_.push_back(id);
    faceOffsets_.push_back(static_cast<int>(faceIndices_.size()));
  }
  /// Adds a quad facing away from (or, when inward, towards) `centre`.
  void addOrientedQuad(int a, int b, int c, int d, const Eigen::Vector3d& centre, bool inward);

  HeadMeshOptions opt_;
  HeadLayout L_;
  int cols_ = 0, rings_ = 0;
  std::vector<double> theta_, phi_;
  int mouthRow_ = 0, mouthCornerCol_ = 0;  // mouthCornerCol_: the +x corner column
  double mouthPhi_ = 0.0, mouthCornerTheta_ = 0.3, mouthRadius_ = 10.5;
  EyeSlit eyeL_, eyeR_;
  std::vector<int> mouthDup_, eyeLDup_, eyeRDup_;  // per column: index of the lower copy, or -1

  std::vector<HeadVertex> info_;
  Eigen::MatrixXd rawSkin_;
  Eigen::MatrixXd neutral_;
  Eigen::MatrixXd normals_;
  std::vector<int> faceOffsets_{0};
  std::vector<int> faceIndices_;
  int skinCount_ = 0;
  Eigen::Vector3d mouthCorner_, lipCentre_;
};

}  // namespace blendmap::core::demo
