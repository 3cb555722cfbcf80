#pragma once
// Reading C3D, the binary marker format optical capture systems write, as a take.
//
// Follows the C3D User Guide (c3d.org). A file is a sequence of 512-byte blocks:
//  - Header (block 1), 16-bit words: byte 1 = first parameter block, byte 2 = 0x50; word 2 points, word 3 analog
//    values per frame, words 4-5 first and last frame, words 7-8 scale (float), word 9 first data block, word 10
//    analog samples per frame, words 11-12 frame rate (float).
//  - Parameter section: c3d_params.h.
//  - Data: per frame, for each point X, Y, Z and a fourth word (camera mask high byte, residual low byte; negative
//    means the sample is invalid), then the frame's analog samples (ANALOG:USED channels x samples per frame).
// Storage: POINT:SCALE > 0 means int16 values, coordinate = value x scale; POINT:SCALE < 0 means float32 values in
// POINT:UNITS, |scale| only scales residuals. The processor type fixes the number encoding (c3d_codec.h).
//
// The reader takes POINT:USED, POINT:SCALE, POINT:RATE, POINT:DATA_START, POINT:FRAMES (integer or float;
// POINT:LONG_FRAMES or TRIAL:ACTUAL_START/END_FIELD when it is 65535), POINT:LABELS, LABELS2, ... (trailing spaces
// trimmed), POINT:UNITS, ANALOG:USED and ANALOG:RATE (analog samples are skipped), falling back to the header where a
// parameter is absent. Frame numbers start at the header's first frame. A sample whose fourth word is negative is
// missing (NaN). Points that are missing in every frame are dropped (a take's markers must each have a sample; they
// are listed in C3dInfo::droppedMarkers); empty labels become "point<n>" and a repeated label gets "#<n>" appended
// (n = the point's 1-based index). Events, force plates and analog values are not read.
//
// Errors name the file and what is wrong: bad key byte, unknown processor type, a parameter section or data section
// cut short, inconsistent counts. (The writer the tests use to make C3D files is tests/support/c3d_writer.h.)

#include <string>
#include <vector>

#include "core/formats/c3d_codec.h"
#include "core/formats/take.h"
#include "core/formats/take_io.h"

namespace blendmap::core {

/// What the file said beyond the take itself.
struct C3dInfo {
  C3dProcessor processor = C3dProcessor::Intel;
  C3dStorage storage = C3dStorage::Float;
  double scale = 0.0;  ///< POINT:SCALE as stored (negative for float storage)
  std::string units;   ///< POINT:UNITS, trimmed ("mm" typically); empty when absent
  int analogChannels = 0;
  int analogSamplesPerFrame = 0;
  std::vector<std::string> droppedMarkers;  ///< points without any valid sample
};

/// Reads a C3D file. `options.fps` is used only when the file gives no positive frame rate.
Take readTakeC3d(const std::string& path, const TakeLoadOptions& options = {});
/// Same, also reporting the storage, units and analog layout.
Take readTakeC3d(const std::string& path, const TakeLoadOptions& options, C3dInfo& info);

}  // namespace blendmap::core
