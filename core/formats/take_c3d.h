#pragma once
// Reading and writing C3D, the binary marker format optical capture systems write.
//
// Follows the C3D User Guide (c3d.org). A file is a sequence of 512-byte blocks:
//  - Header (block 1), 16-bit words: byte 1 = first parameter block, byte 2 = 0x50; word 2 points, word 3 analog
//    values per frame, words 4-5 first and last frame, words 7-8 scale (float), word 9 first data block, word 10
//    analog samples per frame, words 11-12 frame rate (float).
//  - Parameter section: 4 bytes (two ignored, block count, 83 + processor type), then group and parameter records
//    (name length, group id (< 0 for a group), name, int16 offset to the next record, then for a parameter: element
//    type -1 char / 1 byte / 2 int16 / 4 float, dimensions, data, description).
//  - Data: per frame, for each point X, Y, Z and a fourth word (camera mask high byte, residual low byte; negative
//    means the sample is invalid), then the frame's analog samples (ANALOG:USED channels x samples per frame).
// Storage: POINT:SCALE > 0 means int16 values, coordinate = value x scale; POINT:SCALE < 0 means float32 values in
// POINT:UNITS, |scale| only scales residuals. The processor type fixes the number encoding of the whole file:
// 84 Intel (little-endian, IEEE), 85 DEC (little-endian integers, VAX F floats: word-swapped, exponent bias 128 with
// a 0.1f mantissa, i.e. a quarter of the same bits read as IEEE), 86 MIPS/SGI (big-endian, IEEE).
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
// cut short, inconsistent counts.

#include <functional>
#include <string>
#include <vector>

#include "core/formats/take.h"
#include "core/formats/take_io.h"

namespace blendmap::core {

enum class C3dProcessor { Intel = 84, Dec = 85, Mips = 86 };
enum class C3dStorage { Integer, Float };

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

struct C3dWriteOptions {
  C3dStorage storage = C3dStorage::Float;
  /// Integer storage: units per count (coordinate = int16 x scale). Float storage: the residual scale (written as
  /// -scale). 0 picks max |coordinate| / 32000, as the C3D guide recommends.
  double scale = 0.0;
  C3dProcessor processor = C3dProcessor::Intel;
  std::string units = "mm";  ///< POINT:UNITS
  /// Analog channels to interleave with the points (for tests of readers that must skip them).
  int analogChannels = 0;
  int analogSamplesPerFrame = 1;
  /// Value of analog channel `channel`, sample `sample` of frame index `frame`; 0 when unset.
  std::function<double(int frame, int sample, int channel)> analogValue;
};

/// Reads a C3D file. `options.fps` is used only when the file gives no positive frame rate.
Take readTakeC3d(const std::string& path, const TakeLoadOptions& options = {});
/// Same, also reporting the storage, units and analog layout.
Take readTakeC3d(const std::string& path, const TakeLoadOptions& options, C3dInfo& info);

/// Writes a take as C3D, atomically. Frame numbers must be consecutive and between 0 and 65535 at the start.
/// Missing samples are written with residual -1 and zero coordinates. Throws Error when a coordinate does not fit
/// integer storage at the given scale or a float does not fit the DEC range.
void writeTakeC3d(const Take& take, const std::string& path, const C3dWriteOptions& options = {});

/// DEC (VAX F) float conversion on the four bytes as stored in the file; exposed for tests.
double decodeDecFloat(const unsigned char bytes[4]);
/// Encodes a float into VAX F bytes; zero and values too small for VAX F become 0; false when too large.
bool encodeDecFloat(float value, unsigned char bytes[4]);

}  // namespace blendmap::core
