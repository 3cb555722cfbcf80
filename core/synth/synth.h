#pragma once
// Synthetic takes with ground truth: a rig driven by known weight curves, observed through virtual markers.
//
// Markers are placed by farthest-point sampling over the vertices that poses move (on the main surface component,
// so not on teeth or eyeballs), then observed with optional Gaussian noise (rig units), smooth rigid head motion,
// dropped samples, and a unit scale plus offset so the take is not in rig space, after `leadIn` neutral frames. The
// truth is the rig evaluated with the curves, in rig space, every frame.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/formats/marker_map.h"
#include "core/formats/rig.h"
#include "core/formats/take.h"

namespace blendmap::core {

struct SynthOptions {
  /// Number of markers (ignored when `markerVertices` is given).
  int markers = 100;
  /// Explicit marker vertices; empty = farthest-point sampling over `candidates`.
  std::vector<int> markerVertices;
  /// Vertices markers may sit on; empty = moving vertices of the largest connected surface component.
  std::vector<int> candidates;
  /// Standard deviation of Gaussian noise per coordinate, rig units.
  double noise = 0.0;
  /// Add smooth rigid head motion (a few degrees, about a centimetre at face scale).
  bool headMotion = false;
  /// Head motion amplitude multiplier (1 = rotations up to ~6 degrees, translation ~5% of the face size).
  double headMotionScale = 1.0;
  /// Probability that a sample is missing (the first frame is kept whole so it can serve as the neutral frame).
  double occlusion = 0.0;
  /// Multiplies every output coordinate (10 turns a centimetre rig into a millimetre take).
  double unitScale = 1.0;
  /// Add an offset of about the face's size so the take is not in rig space.
  bool offset = true;
  /// Neutral frames before the performance.
  int leadIn = 30;
  /// Seed of the noise, head motion and occlusion.
  uint64_t seed = 1;
  /// Frames per second of the take.
  double fps = 60.0;
  /// Marker names are this prefix and a number (M001, M002, ...).
  std::string markerPrefix = "M";
  /// Name each marker v<its vertex> instead (dense takes: markers that need no map, `retarget --dense`).
  bool nameByVertex = false;
};

struct SynthResult {
  Take take;                           ///< the observed markers
  MarkerMap map;                       ///< marker -> rig vertex
  std::vector<Eigen::MatrixXd> truth;  ///< per frame, #V by 3, rig space
  Eigen::MatrixXd curves;              ///< frames by poses, the true weights (lead-in rows are zero)
};

/// `weights` is frames by rig poses (without the lead-in, which is added).
SynthResult synthesize(const Rig& rig, const Eigen::MatrixXd& weights, const SynthOptions& options = {});

/// Farthest-point sampling of `count` vertices among `candidates` (Euclidean on the neutral); deterministic, starting
/// from the candidate that poses move most.
std::vector<int> farthestPointSample(const Rig& rig, const std::vector<int>& candidates, int count);

/// Default marker candidates: moving vertices of the largest connected component.
std::vector<int> defaultMarkerCandidates(const Rig& rig);

/// Parses "0-9408,12000-12010,17" into a vertex list, bounded by numVertices.
std::vector<int> parseVertexRanges(const std::string& text, int numVertices);

}  // namespace blendmap::core
