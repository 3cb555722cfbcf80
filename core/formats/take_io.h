#pragma once
// Reading and writing takes.
//
// Formats, picked from the file (extension, then content):
//  - long CSV with a header `frame,marker,x,y,z` (one row per present sample; a missing row is an occluded sample);
//  - TRC (Motion Analysis / OpenSim "PathFileType 4" text: a header block, then Frame#, Time, X1 Y1 Z1 ...; empty
//    fields are missing samples);
//  - further readers (Maya ASCII, C3D) register in take_formats.cpp.
// Errors name the file and line (or marker) and say what to fix. Every reader refuses coordinates outside
// kMaxCoordinate and takes beyond `TakeLoadOptions::limits` (util/limits.h) before it allocates the frames.

#include <string>

#include "core/formats/take.h"
#include "core/util/limits.h"

namespace blendmap::core {

struct TakeLoadOptions {
  /// Frame rate to assume when the file does not say (CSV). Must be positive.
  double fps = 60.0;
  /// Frame span and memory bounds, checked before the frames are allocated (util/limits.h).
  ReadLimits limits;
};

/// Reads a take, choosing the reader from the file.
Take loadTake(const std::string& path, const TakeLoadOptions& options = {});

Take readTakeCsv(const std::string& path, const TakeLoadOptions& options = {});
Take readTakeTrc(const std::string& path, const TakeLoadOptions& options = {});

/// Writes the long CSV layout (missing samples are omitted rows), atomically.
void writeTakeCsv(const Take& take, const std::string& path);
/// Same, into a string (for staged outputs).
std::string takeCsvText(const Take& take);
/// Writes TRC, atomically. Missing samples are empty fields.
void writeTakeTrc(const Take& take, const std::string& path, const std::string& units = "mm");

}  // namespace blendmap::core
