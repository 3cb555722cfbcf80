#pragma once
// The registry of take readers: `loadTake` asks each reader whether it recognises a file (by extension, then by
// its first bytes) and uses the first that does. Adding a format means adding one entry in take_formats.cpp.

#include <functional>
#include <string>

#include "core/formats/take.h"
#include "core/formats/take_io.h"

namespace blendmap::core {

struct TakeReader {
  std::string name;  ///< human name, e.g. "TRC"
  /// True when this reader should handle the file (`head` holds its first bytes).
  std::function<bool(const std::string& path, const std::string& head)> recognises;
  std::function<Take(const std::string& path, const TakeLoadOptions& options)> read;
};

/// The reader for this file, or nullptr. Reads the first bytes of the file; a missing file throws Error.
const TakeReader* findTakeReader(const std::string& path);
/// ", Maya ASCII (.ma), C3D" style suffix listing the registered formats beyond CSV and TRC.
std::string takeFormatList();

}  // namespace blendmap::core
