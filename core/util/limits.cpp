#include "core/util/limits.h"

#include <cstdio>

#include "core/util/error.h"
#include "core/util/format.h"

namespace blendmap::core {

namespace {
std::string gigabytes(double bytes) {
  return fmt(bytes >= 1e8 ? "%.1f GB" : "%.3g GB", bytes / 1e9);
}
}  // namespace

std::string coordinateRangeMessage(double v) {
  return "the coordinate " + fmt("%.9g", v) + " is outside the accepted range " + kCoordinateRangeText +
         " (file units; is the file damaged or in the wrong units?)";
}

void checkFrameLimit(int64_t frames, const ReadLimits& limits, const std::string& source, const std::string& what) {
  if (frames <= limits.maxFrames) return;
  throw Error(source + ": " + what + " span " + std::to_string(frames) + " frames, more than the limit of " +
              std::to_string(limits.maxFrames) + " (--max-frames raises it)");
}

void checkMemoryLimit(double bytes, const ReadLimits& limits, const std::string& source, const std::string& what) {
  if (bytes <= limits.maxBytes) return;
  throw Error(source + ": " + what + " needs about " + gigabytes(bytes) + " of memory, more than the limit of " +
              gigabytes(limits.maxBytes) + " (--max-memory raises it)");
}

double takeBytes(double frames, double markers) {
  // Per frame: the Eigen matrix object (16 bytes), its data (24 per marker), malloc's header and rounding (~32),
  // the frame number (4).
  return frames * (24.0 * markers + 52.0);
}

}  // namespace blendmap::core
