#pragma once
// Bringing a take into rig space (method.md, "Alignment").
//
// 1. On the neutral reference (one frame, or the median of a window of frames: neutral_reference.h), a similarity
//    transform (rotation, translation, uniform scale; Umeyama 1991) takes the markers onto the rig neutral's marker
//    vertices: this fixes units and placement.
// 2. On every frame, a rigid transform (no scale) fitted on the stable markers only removes head motion. Stable
//    markers are given by name or chosen automatically (stable_markers.h): the markers that the rig's poses move
//    least, or the take's own rigid cluster when those move more over the take.
// 3. Target displacement r_j(f) = x_j(f) - P0(v_j) (method.md), or, for an actor who is not the rig,
//    x_j(f) - x_j(neutral) (displacement transfer relative to the take's own neutral); by default decided from the
//    neutral fit's residual against the take's noise (neutral_reference.h).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/align/neutral_reference.h"
#include "core/align/stable_markers.h"
#include "core/formats/rig.h"
#include "core/formats/take.h"
#include "core/util/enum_names.h"

namespace blendmap::core {

enum class DisplacementReference {
  Auto,          ///< decided from the data (decideDisplacement): the take's neutral unless it sits on the rig's
  RigNeutral,    ///< r = x(f) - P0(v): method.md's definition; right when the take was made on this rig
  NeutralFrame,  ///< r = x(f) - x(neutral): transfers motion, not shape; right for real actors
};

/// The names of DisplacementReference (--displacement, presets, sessions): what the displacement is relative to.
inline constexpr EnumNames<DisplacementReference, 3> kDisplacementReferenceNames{
    "displacement reference",
    {{
        {DisplacementReference::Auto, "auto"},
        {DisplacementReference::RigNeutral, "rig"},
        {DisplacementReference::NeutralFrame, "take"},
    }}};

struct AlignmentOptions {
  /// Frame number (as in the take file) of the neutral frame, or the first of the neutral window; -1 = the take's
  /// first frame.
  int neutralFrame = -1;
  /// Last frame number of the neutral window (its median is the neutral reference); -1 = the window is neutralFrame
  /// alone.
  int neutralFrameLast = -1;
  /// Stable marker names used to remove head motion; empty = choose automatically (`stable`).
  std::vector<std::string> stableMarkers;
  /// The automatic choice of stable markers.
  StableMarkerOptions stable;
  /// Remove head motion with a per-frame rigid fit (off: only the neutral-frame similarity is applied).
  bool stabilize = true;
  /// Rigid fits drop stable markers whose residual exceeds this multiple of the median residual, then refit.
  double outlierFactor = 3.0;
  /// Expression-compensated stabilisation: after the stable-marker fit, this many rounds of (a) a global bounded
  /// least-squares fit of every pose weight in [0, 1] to all markers, (b) a rigid refit of all markers onto where that
  /// expression puts them. Each round lowers the joint residual of head pose and expression. Why: no marker on a
  /// face is truly stable (ICT-FaceKit's least-moving sampled markers still move 0.5-1 mm under some pose), and the
  /// stable-marker fit absorbs that motion into the head pose, an error every solver then inherits (on a noise-free
  /// ICT take it alone leaves a global solve at 0.10 of the do-nothing error; compensated: 0.00). 0 = off (method.md's
  /// stable-marker fit only).
  int expressionRounds = 0;
  /// At most this many markers (an even subsample) take part in the compensation's fits (dense takes).
  int expressionMaxMarkers = 400;
  /// What the target displacement is measured from (Auto: decided by `displacementDecision`).
  DisplacementReference reference = DisplacementReference::Auto;
  /// How Auto decides.
  DisplacementDecisionOptions displacementDecision;
  /// Take marker indices that take no part in any fit (held-out markers): they are aligned and measured only.
  std::vector<int> excluded;
};

struct Alignment {
  int neutralFrameIndex = 0;  ///< index into the take's frames (the window's first)
  int neutralFrameCount = 1;  ///< frames in the neutral window
  DisplacementReference reference = DisplacementReference::RigNeutral;  ///< the one used (never Auto)
  DisplacementDecision displacementDecision;  ///< why (with Auto; else the reason says it was asked for)
  StableMarkerChoice stableChoice;            ///< how the automatic stable markers were chosen (empty when named)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< similarity: x_rig = scale * R * x + t
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;
  double neutralRms = 0.0;                    ///< RMS of the similarity fit on the neutral frame, rig units
  std::vector<int> stableMarkers;             ///< take marker indices used for stabilisation
  std::vector<Eigen::Isometry3d> headMotion;  ///< per frame: the rigid transform that was removed
  std::vector<double> stableRms;              ///< per frame: RMS residual of the rigid fit on stable markers, rig units
  /// per frame, with expressionRounds > 0: RMS residual of all compensation markers after the last round, rig units
  std::vector<double> compensatedRms;
  int framesWithoutStableFit = 0;             ///< frames where too few stable markers were present (previous pose kept)
  std::vector<Eigen::MatrixXd> aligned;       ///< per frame, #M by 3 marker positions in rig space (NaN = missing)
  std::vector<Eigen::MatrixXd> displacement;  ///< per frame, #M by 3 target displacements r (NaN = missing)
};

/// Aligns `take` to `rig`; markerVertices[m] is the rig vertex of take marker m. Throws Error (naming the frame or
/// markers) when the neutral frame has fewer than three markers or stable markers are unknown.
Alignment alignTake(const Take& take, const Rig& rig, const std::vector<int>& markerVertices,
                    const AlignmentOptions& options = {});

/// Least-squares similarity (or rigid when withScale is false) taking src rows onto dst rows (both k by 3).
Eigen::Isometry3d fitRigid(const Eigen::MatrixXd& src, const Eigen::MatrixXd& dst);
void fitSimilarity(const Eigen::MatrixXd& src, const Eigen::MatrixXd& dst, Eigen::Matrix3d& R, Eigen::Vector3d& t,
                   double& scale);

}  // namespace blendmap::core
