#include "core/model/label_set.h"

#include <cassert>
#include <string>
#include <utility>

#include "core/util/error.h"

namespace blendmap::core {

LabelSet::LabelSet(int numPoses) : numPoses_(numPoses) {
  if (numPoses < 2) throw Error("a pose set needs at least two poses besides the neutral");
  if (numPoses > 32767) throw Error("too many poses");
  for (int a = 0; a < numPoses; ++a)
    for (int b = a + 1; b < numPoses; ++b) {
      a_.push_back(static_cast<int16_t>(a));
      b_.push_back(static_cast<int16_t>(b));
    }
}

int LabelSet::index(int a, int b) const {
  if (a > b) std::swap(a, b);
  // Labels before row a: sum_{k<a} (P-1-k) = a(2P-a-1)/2.
  return a * (2 * numPoses_ - a - 1) / 2 + (b - a - 1);
}

void requireValidLabel(const LabelSet& labels, int label, int feature, int frameIndex) {
  if (labels.valid(label)) return;
  assert(!"a solver chose an invalid label (non-finite costs)");
  throw Error("internal: no valid pose set for feature " + std::to_string(feature) +
              (frameIndex >= 0 ? " at frame index " + std::to_string(frameIndex) : std::string()) + " (label " +
              std::to_string(label) + " of " + std::to_string(labels.size()) +
              "): its costs are not finite. The take or rig probably holds an absurd value; please report this "
              "with the input files");
}

}  // namespace blendmap::core
