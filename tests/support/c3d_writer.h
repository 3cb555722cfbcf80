#pragma once
// Writing takes as C3D, for the tests (round trips through core/formats/take_c3d.h and fixtures for damaged files).
// Only tests write C3D, so the writer lives in the test support library; it encodes numbers with the reader's
// codec (core/formats/c3d_codec.h) and lays the parameter section out as c3d_params.h reads it.

#include <functional>
#include <string>

#include "core/formats/c3d_codec.h"
#include "core/formats/take.h"

namespace blendmap::test {

struct C3dWriteOptions {
  core::C3dStorage storage = core::C3dStorage::Float;
  /// Integer storage: units per count (coordinate = int16 x scale). Float storage: the residual scale (written as
  /// -scale). 0 picks max |coordinate| / 32000, as the C3D guide recommends.
  double scale = 0.0;
  core::C3dProcessor processor = core::C3dProcessor::Intel;
  std::string units = "mm";  ///< POINT:UNITS
  /// Analog channels to interleave with the points (for tests of readers that must skip them).
  int analogChannels = 0;
  int analogSamplesPerFrame = 1;
  /// Value of analog channel `channel`, sample `sample` of frame index `frame`; 0 when unset.
  std::function<double(int frame, int sample, int channel)> analogValue;
};

/// Writes a take as C3D, atomically. Frame numbers must be consecutive and between 0 and 65535 at the start.
/// Missing samples are written with residual -1 and zero coordinates. Throws Error when a coordinate does not fit
/// integer storage at the given scale or a float does not fit the DEC range.
void writeTakeC3d(const core::Take& take, const std::string& path, const C3dWriteOptions& options = {});

}  // namespace blendmap::test
