#pragma once
// Reading baked locator animation from Maya ASCII scenes (.ma) as a take.
//
// The scene is read by the Maya ASCII parser (maya_ascii.h); this binding turns its transforms and curves into
// markers and samples, using only what a baked marker take needs:
//
//  - `currentUnit -l <unit> -t <unit>`: the linear unit (positions are returned as written, in that unit; it is
//    reported in MayaTakeInfo) and the time unit key times are written in: game 15, film 24, pal 25, ntsc 30,
//    show 48, palf 50, ntscf 60 frames per second, `<n>fps` (e.g. `120fps`, `29.97fps`), sec, millisec, min, hour.
//    Without the statement Maya's defaults apply (centimeter, film).
//  - `createNode transform|joint -n "<name>" [-p "<parent>"]`: marker candidates. A marker is a transform with at
//    least one translate curve; transforms holding a camera or light shape are never markers. Markers keep the order
//    in which the file creates them and are named by the short node name (the DAG path without the leading `|` when
//    two markers share a short name).
//  - `createNode animCurveTL -n "<curve>"` with `setAttr -s <n> ".ktv"` and `setAttr ".ktv[a:b]" t0 v0 t1 v1 ...`:
//    the keys (time in the time unit, value in the linear unit). Tangents are not evaluated.
//  - Which axis a curve drives: `connectAttr "<curve>.o" "<transform>.tx"` (ty, tz, translateX/Y/Z) when present;
//    otherwise the naming convention `<transform>_translateX|Y|Z` (an optional numeric suffix is allowed). An axis
//    without a curve takes the transform's static `setAttr ".t"` / `".tx"` value (0 by default), as Maya would.
//    Parent transforms are not applied: positions are the markers' own translate values. Referenced scenes
//    (`file -r`) are not followed.
//
// Time grid. The take's frame spacing is the most common spacing between consecutive keys (AnimFace: keys every
// 0.4 film frames, so 24 / 0.4 = 60 fps). Frame numbers are key times in those frames, rounded: keys at 0, 0.4,
// 0.8 film give frames 0, 1, 2. A marker has a sample at a frame when the frame lies inside the time range of all
// its curves and one of its curves has a key at (the nearest grid point to) that frame; grid frames with no key are
// missing samples (NaN). Where a marker's X, Y and Z curves have different key times (or keys off the grid) the
// values are resampled onto the grid by linear interpolation between neighbouring keys; such markers are listed in
// MayaTakeInfo::resampledMarkers. Keys that sit on the grid are taken exactly.
//
// Errors name the file and line: not a Maya ASCII file, a statement or string cut off by the end of the file,
// malformed numbers, a `.ktv` list with the wrong number of values, fewer keys than `setAttr -s` declared, key times
// that do not increase, two curves driving one axis, no translate-animated transform at all.

#include <string>
#include <vector>

#include "core/formats/maya_ascii.h"
#include "core/formats/take.h"
#include "core/formats/take_io.h"

namespace blendmap::core {

/// What the scene said beyond the take itself.
struct MayaTakeInfo {
  std::string linearUnit = "centimeter";      ///< `currentUnit -l`, as written (positions are in this unit)
  double metresPerUnit = 0.01;                ///< 0.01 for centimetres, 0.001 for millimetres, ...
  std::string timeUnit = "film";              ///< `currentUnit -t`, as written
  double timeUnitFps = 24.0;                  ///< time units per second (film: 24)
  double keyStep = 1.0;                       ///< spacing of the key grid in time units (AnimFace: 0.4)
  double firstKeyTime = 0.0;                  ///< earliest key, in time units
  std::vector<std::string> resampledMarkers;  ///< markers whose curves' keys were interpolated onto the grid
};

/// Reads a Maya ASCII scene's translate-animated transforms as a take. Of `options` only the limits apply (the
/// file always gives the frame rate): the key grid may span at most `limits.maxFrames` frames.
Take readTakeMaya(const std::string& path, const TakeLoadOptions& options = {});
/// Same, also reporting units and the time grid.
Take readTakeMaya(const std::string& path, const TakeLoadOptions& options, MayaTakeInfo& info);

}  // namespace blendmap::core
