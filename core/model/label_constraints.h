#pragma once
// Artist constraints on pose sets (issue 14, part 3): for some features over a frame range, force a pose set, forbid
// poses, or restrict the poses to a list. Solvers honour them as hard constraints: a label a constraint rules out
// gets an infinite unary cost for that feature and frame (Retargeter::solvePairFrame), so BP, the independent
// baseline, pruning, certificates and the take schedule all see the same restricted problem.
//
// The file (`--constraints c.json`):
//   {"constraints": [
//     {"markers": ["M012", "M013"], "frames": [120, 180], "force": ["jawOpen", "mouthClose"]},
//     {"markers": ["M030"], "forbid": ["mouthPucker"]},
//     {"markers": ["M001", "M002"], "only": ["browInnerUp_L", "browInnerUp_R", "browDown_L"]}]}
// `frames` are take frame numbers (as in labels.csv), inclusive; without it the whole take. Every entry needs
// markers (features of the run) and exactly one of force (two poses), forbid (poses) or only (at least two poses).

#include <string>
#include <vector>

#include "core/model/label_set.h"

namespace blendmap::core {

struct LabelConstraint {
  std::vector<int> features;          ///< feature indices it applies to
  int firstFrame = 0, lastFrame = 0;  ///< take frame indices (0-based, inclusive)
  int forced = -1;                    ///< force: the one allowed label, else -1
  std::vector<char> posesAllowed;     ///< forbid / only: per pose, whether a label may hold it (empty for force)
  std::string description;            ///< one line for reports and errors, with the file's entry number
};

struct LabelConstraints {
  std::string source;  ///< the file
  std::vector<LabelConstraint> items;
  std::vector<std::string> featureNames;  ///< the run's features' marker names, for errors
  bool empty() const { return items.empty(); }
  /// Whether some constraint covers frame index `frame`.
  bool touches(int frame) const;
  /// Sets the unary cost of every label the constraints rule out at frame index `frame` to +infinity (`unary` F by
  /// L row-major). Throws Error naming the constraint, the marker and the frame when a feature is left no label.
  void apply(int frame, const LabelSet& labels, float* unary) const;
};

/// Parses the constraints JSON text. `featureNames` are the run's features' marker names, `frameNumbers` the take's,
/// `poseNames` the rig's. Throws Error naming `source`, the entry and what is wrong (an unknown marker or pose, a
/// frame range outside the take, a constraint that leaves no pose pair).
LabelConstraints parseLabelConstraints(const std::string& text, const std::string& source,
                                       const std::vector<std::string>& featureNames,
                                       const std::vector<int>& frameNumbers, const std::vector<std::string>& poseNames);

}  // namespace blendmap::core
