#pragma once
// The take's own neutral and what the target displacements are measured from (alignment.h, steps 1 and 3).
//
// The neutral reference is one frame or, for a window of frames, the per-marker median of the window's frames, each
// first rigidly aligned to the window's first frame on the markers present in both (a neutral face is rigid, and the
// head may drift inside the window): one noisy or blinking frame then does not offset the whole take.
//
// Whether displacements are measured from the rig's neutral (method.md: r = x - P0(v)) or from the take's own
// neutral (displacement transfer: r = x - x_neutral) is decided from the data: after the neutral similarity fit, a
// take made on the rig sits on the rig's neutral up to its noise, while an actor who is not the rig leaves a residual
// (the shape difference of the two faces) far above it. The noise level is estimated from the take itself (the
// median size of its markers' second differences over time), so no threshold in rig units is needed.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/formats/take.h"

namespace blendmap::core {

/// The neutral reference (#M by 3, take units; NaN where a marker is missing in every frame of the window) of the
/// frames with indices first..last (inclusive; first == last: that frame as it is).
Eigen::MatrixXd neutralReference(const Take& take, int first, int last);

/// The take's marker noise, as the RMS 3-D error of one sample (take units), estimated robustly from second
/// differences over time: with independent per-axis noise sigma, |x(f+1) - 2x(f) + x(f-1)| has median 3.77 sigma,
/// and a sample's RMS 3-D error is sqrt(3) sigma. Smooth motion adds little at capture rates; fast motion biases the
/// estimate up, which errs towards keeping the rig's neutral. 0 with fewer than three frames.
double markerNoiseLevel(const Take& take, int maxFrames = 4000);

struct DisplacementDecisionOptions {
  /// The take's neutral is "on the rig" when the neutral fit's RMS residual is at most this many times the noise.
  double noiseFactor = 3.0;
  /// ...or at most this fraction of the rig's bounding-box diagonal (noise-free synthetic takes).
  double diagonalFloor = 1e-4;
};

struct DisplacementDecision {
  bool takeNeutral = false;  ///< measure from the take's neutral (else the rig's)
  double noiseLevel = 0.0;   ///< markerNoiseLevel in rig units
  double threshold = 0.0;    ///< the neutral RMS above which the take's neutral is used, rig units
  std::string reason;        ///< one line for the summary and report.json
};

/// Decides from the neutral fit's RMS residual (rig units), the noise level (rig units) and the rig's diagonal.
DisplacementDecision decideDisplacement(double neutralRms, double noiseLevel, double rigDiagonal,
                                        const DisplacementDecisionOptions& options = {});

}  // namespace blendmap::core
