#pragma once
// The limits every reader applies before it allocates, and the coordinate range of takes and rigs.
//
// A few bytes of a file can ask for gigabytes: two CSV rows at frames 0 and 9,999,999, a Live Link timecode that
// jumps by a day, a Maya curve keyed across a year. Readers therefore estimate what a take, a rig or a truth cache
// will need and refuse it, naming the file and the option that raises the limit, instead of running out of memory.
// The README's "Limits" section lists every limit and what a user sees.
//
// Coordinates: a take or rig coordinate must lie in [-kMaxCoordinate, kMaxCoordinate] in the file's own units
// (10 km in millimetres, far beyond any capture volume). The bound keeps every squared residual the solvers form
// (about 1e14 before scaling) far inside float range, so costs and beliefs stay finite; a coordinate of 1e20 made
// every belief infinite and crashed BP. NaN and infinity are refused as well.

#include <cmath>
#include <cstdint>
#include <string>

namespace blendmap::core {

inline constexpr double kMaxCoordinate = 1e7;
/// How messages state the coordinate range.
inline constexpr const char* kCoordinateRangeText = "[-1e7, 1e7]";

/// True when `v` is finite and within the coordinate bound.
inline bool coordinateInRange(double v) {
  return std::abs(v) <= kMaxCoordinate;  // false for NaN
}

/// "the coordinate 1e+20 is outside the accepted range [-1e7, 1e7] ..." for a reader's message.
std::string coordinateRangeMessage(double v);

struct ReadLimits {
  /// Most frames a take may span, from its first to its last frame number (CSV, TRC, Maya, C3D) or after
  /// resampling (Live Link). 1,000,000 frames are 4.6 hours at 60 fps. `blendmap retarget --max-frames`.
  int64_t maxFrames = 1'000'000;
  /// Most memory, in bytes, one input may need once loaded (a take, a rig, a truth cache), and the solution and
  /// outputs of one retarget. `blendmap retarget --max-memory` (in GB).
  double maxBytes = 8e9;
};

/// Throws Error("<source>: ... <frames> frames, more than the limit of ... (--max-frames raises it)").
/// `what` says what spans them ("the frame numbers 0 .. 9999999").
void checkFrameLimit(int64_t frames, const ReadLimits& limits, const std::string& source, const std::string& what);
/// Throws Error("<source>: <what> needs about X GB of memory, more than the limit of Y GB (--max-memory raises it)").
void checkMemoryLimit(double bytes, const ReadLimits& limits, const std::string& source, const std::string& what);

/// Bytes a take of `frames` x `markers` occupies (one #M by 3 double matrix per frame, with its allocation).
double takeBytes(double frames, double markers);

}  // namespace blendmap::core
