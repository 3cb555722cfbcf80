#pragma once
// A marker take: per frame, the 3-D position of each tracked marker, in the capture's own units and space.
//
// Missing samples (occlusion, a missing CSV row, a C3D residual < 0) are stored as NaN and tested with present().
// Frame numbers are kept as the file gave them so outputs line up with the user's timeline.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace blendmap::core {

struct Take {
  std::string source;                      ///< file it came from
  double fps = 60.0;                       ///< frames per second
  std::vector<std::string> markerNames;    ///< #M names, unique
  std::vector<int> frameNumbers;           ///< #F frame numbers as in the file
  std::vector<Eigen::MatrixXd> positions;  ///< #F matrices, each #M by 3; NaN rows are missing samples

  int numFrames() const { return static_cast<int>(positions.size()); }
  int numMarkers() const { return static_cast<int>(markerNames.size()); }
  bool present(int frame, int marker) const { return !std::isnan(positions[frame](marker, 0)); }
  int markerIndex(const std::string& name) const;
  /// Fraction of (frame, marker) samples that are missing.
  double missingFraction() const;
  /// Throws Error (naming the source) when the take is empty or inconsistent, or a present sample has a coordinate
  /// outside the coordinate bound (util/limits.h; the readers check this line by line already).
  void validate() const;
};

}  // namespace blendmap::core
