#pragma once
// A retarget's labels.csv read back: per frame, every feature's pose set and weights, which with the rig and the
// run's blend options (report.json's "blend") rebuild the blended mesh exactly (what `export --split` exports).
//
// labels.csv has one row per (frame, feature): `frame,marker,vertex,pose_a,pose_b,w0,wa,wb` and, for pose sets of
// three to six poses, `pose_c,wc,...` after them. Features appear in the same order in every frame.

#include <string>
#include <vector>

#include "core/formats/rig.h"

namespace blendmap::core {

struct FeatureLabels {
  std::vector<std::string> markers;  ///< F: the feature's marker name
  std::vector<int> vertices;         ///< F: the feature's rig vertex (0-based), as given to the Blender
  std::vector<int> frameNumbers;     ///< one per frame, as in the take
  int slots = 2;                     ///< poses per feature besides the neutral (2 for pairs, up to 6 for sets)
  /// frames x F x slots, frame-major: the rig pose index of each slot and its weight (the neutral's is 1 - sum).
  std::vector<int> poses;
  std::vector<float> weights;

  int numFrames() const { return static_cast<int>(frameNumbers.size()); }
  int numFeatures() const { return static_cast<int>(vertices.size()); }
  int pose(int frame, int feature, int slot) const { return poses[index(frame, feature, slot)]; }
  float weight(int frame, int feature, int slot) const { return weights[index(frame, feature, slot)]; }

 private:
  size_t index(int frame, int feature, int slot) const {
    return (static_cast<size_t>(frame) * vertices.size() + static_cast<size_t>(feature)) * slots + slot;
  }
};

/// Parses labels.csv text against the rig (pose names, vertex count). Throws Error naming `source`, the line and what
/// is wrong: a pose the rig does not have, a vertex outside it, a row of another feature order, a non-number, a
/// file of the global solver (which has no pose sets).
FeatureLabels parseFeatureLabels(const std::string& text, const std::string& source, const Rig& rig);

}  // namespace blendmap::core
