#pragma once
// The accepted range of every solve setting a user types, written once for all the places that read one: both
// command lines (their shared option declarations in app/options/solve_options.h and `retarget`'s own in
// app/cli/solve_options.cpp), studio sessions, the studio's solve scheduler and its parameter sliders. A value
// outside its range is refused with the range in the message, never clamped.

#include <charconv>
#include <string>

namespace blendmap::core {

/// The closed interval [min, max]. NaN is in no range; infinities are outside every finite one.
struct ValueRange {
  double min;
  double max;
  bool contains(double v) const { return v >= min && v <= max; }
  /// "[0, 0.999]", each bound in the shortest text that reads back exactly.
  std::string text() const {
    char buf[64];
    char* p = buf;
    *p++ = '[';
    p = std::to_chars(p, buf + 30, min).ptr;
    *p++ = ',';
    *p++ = ' ';
    p = std::to_chars(p, buf + 60, max).ptr;
    *p++ = ']';
    return std::string(buf, p);
  }
};

namespace limits {
inline constexpr ValueRange kKs{0.0, 1e6};           ///< SolveParams::ks, normalised cost units
inline constexpr ValueRange kKt{0.0, 1e6};           ///< SolveParams::kt
inline constexpr ValueRange kMaxSweeps{1, 10000};    ///< BpOptions::maxSweeps (an integer)
inline constexpr ValueRange kTolerance{0.0, 1e6};    ///< BpOptions::tolerance
inline constexpr ValueRange kDamping{0.0, 0.999};    ///< BpOptions::damping: 1 would never update a message
inline constexpr ValueRange kGlobalKt{0.0, 1e6};     ///< GlobalSolveOptions::temporal
inline constexpr ValueRange kGlobalL1{0.0, 1e6};     ///< GlobalSolveOptions::l1 (normalised units)
inline constexpr ValueRange kGlobalL2{0.0, 1e6};     ///< GlobalSolveOptions::l2 (normalised units)
inline constexpr ValueRange kSetSize{2, 6};          ///< PoseSetOptions::setSize (an integer)
inline constexpr ValueRange kSetCandidates{2, 64};   ///< PoseSetOptions::candidatePoses (an integer)
inline constexpr ValueRange kRefitWeight{0.0, 1e6};  ///< BlendRefitOptions regularisation, smoothness, temporal
inline constexpr ValueRange kFps{1e-3, 1e5};         ///< frame rate of a take that does not say
inline constexpr ValueRange kFrameNumber{-1, 1e9};   ///< a take frame number (-1: none chosen)
}  // namespace limits

}  // namespace blendmap::core
