#pragma once
// The options `blendmap retarget` / `demo` / `eval` and `blendmap-studio` share, declared once: their names,
// defaults, accepted ranges and help text. Neither program declares any of these itself, so a limit cannot differ
// between them (before, --damping stopped at 0.999 in one and 0.99 in the other).

#include <string>
#include <vector>

#include "app/options/option_spec.h"
#include "core/retarget/retargeter.h"
#include "core/retarget/solve_limits.h"

namespace blendmap::app::options {

// The solve parameters (core::SolveParams).
extern const ChoiceOption kSolver;
// Their ranges are core/retarget/solve_limits.h's, which sessions and the studio's sliders use too.
namespace lim = core::limits;
inline constexpr RealOption kKs{"ks",         "X",          0.1,
                                lim::kKs.min, lim::kKs.max, "spatial smoothness weight k_s (normalised cost units)"};
inline constexpr RealOption kKt{"kt",         "Y",          0.1,
                                lim::kKt.min, lim::kKt.max, "temporal smoothness weight k_t (normalised cost units)"};
inline constexpr IntOption kMaxSweeps{"max-sweeps",
                                      "N",
                                      6,
                                      static_cast<long long>(lim::kMaxSweeps.min),
                                      static_cast<long long>(lim::kMaxSweeps.max),
                                      "cap on BP forward+backward sweeps per frame"};
inline constexpr RealOption kDamping{
    "damping", "D", 0.0, lim::kDamping.min, lim::kDamping.max, "BP message damping: m = (1 - D) m_new + D m_old"};

// The take's alignment (core::AlignmentOptions), cost scale (core::CostOptions) and frame rate.
extern const ChoiceOption kDisplacement;
extern const ChoiceOption kStableChoice;
extern const ChoiceOption kCostScale;
inline constexpr TextOption kNeutralFrames{"neutral-frames", "A-B",
                                           "neutral reference: the per-marker median of take frames A..B (each "
                                           "rigidly aligned to A), so one noisy frame does not offset the take",
                                           "--neutral-frame alone"};
inline constexpr TextOption kStable{"stable", "M1,M2,...", "markers used to remove head motion",
                                    "the markers poses move least"};
inline constexpr IntOption kNeutralFrame{"neutral-frame",
                                         "N",
                                         -1,
                                         static_cast<long long>(lim::kFrameNumber.min),
                                         static_cast<long long>(lim::kFrameNumber.max),
                                         "take frame number of the neutral frame used for alignment (-1: the first)",
                                         "first frame"};
inline constexpr RealOption kFps{"fps",         "F",           60.0,
                                 lim::kFps.min, lim::kFps.max, "frame rate when the take does not say"};

/// --solver, --ks, --kt, --max-sweeps, --damping as parsed.
struct SolveParamOptions {
  std::string solver;
  double ks = 0, kt = 0, damping = 0;
  int maxSweeps = 0;
  /// Writes the values into `params` (after parsing and presets; the solver name has been validated).
  void applyTo(core::SolveParams& params) const;
};
void declare(CLI::App& app, SolveParamOptions& values);

/// --displacement, --stable, --stable-choice, --neutral-frame(s), --cost-scale, --fps as parsed.
struct TakeOptions {
  std::string displacement;   ///< auto (decided from the data), rig (method.md) or take (the take's own neutral)
  std::string stable;         ///< comma-separated marker names ("": chosen automatically)
  std::string stableChoice;   ///< auto, rig or take: how they are chosen automatically
  int neutralFrame = -1;      ///< take frame number (-1: the first frame)
  std::string neutralFrames;  ///< "A-B" or "A" ("": neutralFrame alone)
  std::string costScale;      ///< take, rig or raw
  double fps = 0;
  std::vector<std::string> stableMarkers() const;
  /// Writes the alignment and cost-scale choices into `setup`. Throws UsageError for a malformed --neutral-frames
  /// or one that disagrees with --neutral-frame.
  void applyTo(core::RetargetSetup& setup) const;
};
void declare(CLI::App& app, TakeOptions& values);

}  // namespace blendmap::app::options
