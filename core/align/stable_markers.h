#pragma once
// Choosing the stable markers that the per-frame rigid fit uses to remove head motion (alignment.h, step 2).
//
// Two automatic choices, both of `count` markers spread enough for a rigid fit:
//  - Rig: the markers whose vertices the rig's poses move least (method.md's choice). Right when the take was made
//    on the rig; on an actor who is not the rig it can pick markers the actor moves (a raised brow).
//  - Take: the markers whose mutual distances vary least over the take: the cluster that moves rigidly with the
//    skull (forehead on a jaw take, the nose on a brow take). Distances do not change under head motion, so no
//    stabilisation is needed to measure them. The cluster is grown from the marker whose distances to the others
//    vary least (median), adding each time the marker whose distances to the cluster's members vary least (RMS),
//    among the half of the markers the rig's poses move least (a part the take happens not to move, like the lower
//    face on a brow take, is no reference for the frames where it does).
// StableChoice::Auto measures both sets by the same yardstick, the RMS over their pairs of the standard deviation of
// the pair's distance over the take (rigidity, rig units), and keeps the take's set when the rig's moves clearly more.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/formats/rig.h"
#include "core/formats/take.h"
#include "core/util/enum_names.h"

namespace blendmap::core {

enum class StableChoice {
  Auto,  ///< the take's rigid cluster when the rig's choice moves clearly more over the take, else the rig's
  Rig,   ///< the markers the rig's poses move least (method.md)
  Take,  ///< the markers whose mutual distances vary least over the take
};

/// The names of StableChoice (--stable-choice, presets, report.json).
inline constexpr EnumNames<StableChoice, 3> kStableChoiceNames{"stable marker choice",
                                                               {{
                                                                   {StableChoice::Auto, "auto"},
                                                                   {StableChoice::Rig, "rig"},
                                                                   {StableChoice::Take, "take"},
                                                               }}};

struct StableMarkerOptions {
  /// Which automatic choice (explicit names given to alignTake bypass all of this).
  StableChoice choice = StableChoice::Auto;
  /// Both choices take this fraction of the candidate markers...
  double fraction = 0.2;
  /// ...but at least this many (a rigid fit needs three).
  int minCount = 4;
  /// Auto keeps the rig's set unless its rigidity exceeds the take's by this factor: on a take made on the rig both
  /// sets are rigid up to noise, and the rig's set is then the better-founded one.
  double preferTakeFactor = 1.5;
  /// The take-based choice is skipped (Auto keeps the rig's) above this many candidates: it compares every pair.
  int maxTakeCandidates = 600;
  /// At most this many frames (an even stride) are used to measure distances.
  int maxFrames = 2000;
};

struct StableMarkerChoice {
  std::vector<int> markers;               ///< take marker indices, sorted
  StableChoice used = StableChoice::Rig;  ///< Rig or Take
  std::vector<int> rigMarkers;            ///< the rig-based set
  std::vector<int> takeMarkers;           ///< the take-based set (empty when skipped)
  double rigRigidity = 0.0;               ///< RMS pair-distance deviation of the rig-based set over the take, rig units
  double takeRigidity = 0.0;              ///< the same for the take-based set (0 when skipped)
  std::string reason;                     ///< one line: which set and why
};

/// Chooses the stable markers among the take markers not in `excluded` (held-out markers). `markerVertices[m]` is
/// the rig vertex of marker m; `scale` converts take units to rig units (the neutral similarity's scale).
StableMarkerChoice chooseStableMarkers(const Take& take, const Rig& rig, const std::vector<int>& markerVertices,
                                       const std::vector<bool>& excluded, double scale,
                                       const StableMarkerOptions& options = {});

/// The rigidity of a marker set over the take: RMS over its pairs of the standard deviation of the pair's distance
/// (over frames where both are present, at most `maxFrames` of them), in take units.
double markerSetRigidity(const Take& take, const std::vector<int>& markers, int maxFrames = 2000);

/// Second over first singular value of the centred rows (k by 3): 0 for collinear points, whose rotation about their
/// line a rigid fit cannot determine.
double pointSpread(const Eigen::MatrixXd& points);

}  // namespace blendmap::core
