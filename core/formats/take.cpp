#include "core/formats/take.h"

#include <cmath>
#include <unordered_set>

#include "core/util/error.h"
#include "core/util/limits.h"

namespace blendmap::core {

int Take::markerIndex(const std::string& name) const {
  for (int m = 0; m < numMarkers(); ++m)
    if (markerNames[m] == name) return m;
  return -1;
}

double Take::missingFraction() const {
  if (positions.empty() || markerNames.empty()) return 0.0;
  long missing = 0;
  for (int f = 0; f < numFrames(); ++f)
    for (int m = 0; m < numMarkers(); ++m) missing += present(f, m) ? 0 : 1;
  return static_cast<double>(missing) / (static_cast<double>(numFrames()) * numMarkers());
}

void Take::validate() const {
  if (markerNames.empty()) throw Error(source + ": the take has no markers");
  if (positions.empty()) throw Error(source + ": the take has no frames");
  if (frameNumbers.size() != positions.size()) throw Error(source + ": internal: frame numbers and frames disagree");
  if (!(fps > 0.0) || !std::isfinite(fps)) throw Error(source + ": the frame rate must be positive");
  std::unordered_set<std::string> seen;
  for (const auto& n : markerNames)
    if (!seen.insert(n).second) throw Error(source + ": marker '" + n + "' appears twice");
  for (const auto& p : positions)
    if (p.rows() != numMarkers() || p.cols() != 3) throw Error(source + ": internal: a frame has the wrong size");
  // The readers check coordinates line by line; this catches takes made in memory (synth, the studio, tests).
  for (int f = 0; f < numFrames(); ++f)
    for (int m = 0; m < numMarkers(); ++m)
      for (int k = 0; k < 3; ++k) {
        const double v = positions[f](m, k);
        if (!std::isnan(positions[f](m, 0)) && !coordinateInRange(v))
          throw Error(source + ": frame " + std::to_string(frameNumbers[f]) + ", marker '" + markerNames[m] +
                      "': " + coordinateRangeMessage(v));
      }
  for (int m = 0; m < numMarkers(); ++m) {
    bool any = false;
    for (int f = 0; f < numFrames() && !any; ++f) any = present(f, m);
    if (!any) throw Error(source + ": marker '" + markerNames[m] + "' has no samples in any frame; remove it");
  }
}

}  // namespace blendmap::core
