#pragma once
// Reading whole files and splitting delimited text, with errors that name the file.

#include <string>
#include <string_view>
#include <vector>

namespace blendmap::core {

/// Reads a whole file. Throws Error naming the path and `what` ("rig manifest", "take", ...) when it cannot, and
/// refuses anything but a regular file (requireRegularFile).
std::string readTextFile(const std::string& path, const std::string& what);

/// Throws Error unless `path` names a regular file (or a symlink to one): a missing path, a folder, a symlink loop,
/// a FIFO, a device or a socket. Checked without opening (opening a FIFO blocks until a writer appears, and a
/// device such as /dev/zero never ends), so every reader calls this before it opens its input.
void requireRegularFile(const std::string& path, const std::string& what);

/// Splits one line on `sep`, trimming spaces and a trailing '\r' from each field. Quotes are honoured for CSV.
std::vector<std::string> splitFields(std::string_view line, char sep = ',');

/// Strict number parsing: the whole field must be a finite number. Returns false otherwise.
bool parseDouble(std::string_view field, double& out);
bool parseInt(std::string_view field, long& out);

/// Lower-cases ASCII.
std::string toLower(std::string s);
/// File name without folder and extension ("/a/b/jawOpen.obj" -> "jawOpen").
std::string fileStem(const std::string& path);
/// Lower-case extension without the dot ("take.TRC" -> "trc").
std::string fileExtension(const std::string& path);

}  // namespace blendmap::core
