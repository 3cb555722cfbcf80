#pragma once
// Atomic writes: nothing a user made is ever left half-written.
//
// `writeFileAtomic` writes to a temporary file beside the target and renames it over the target, so a reader sees
// the old file or the new one, never a torn one. `OutputStaging` does the same for a set of files that belong
// together (a retarget's labels, curves, cache and report): every file is written into a hidden staging folder
// next to the output folder and moved into place only when all of them succeeded; on failure or destruction without
// `commit()` the staging folder is removed and the output folder is left exactly as it was.

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace blendmap::core {

/// Writes `bytes` to `path` atomically (temporary file + rename). Throws Error naming the path on failure.
void writeFileAtomic(const std::string& path, const std::string& bytes);
/// Same, with the content produced by a writer callback on a binary stream.
void writeFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& writer);

class OutputStaging {
 public:
  /// `outDir` is created on commit if it does not exist. Throws if it exists and is not a folder.
  explicit OutputStaging(std::string outDir);
  ~OutputStaging();
  OutputStaging(const OutputStaging&) = delete;
  OutputStaging& operator=(const OutputStaging&) = delete;

  /// Writes one file (relative name) into the staging folder.
  void write(const std::string& name, const std::string& bytes);
  void write(const std::string& name, const std::function<void(std::ostream&)>& writer);
  /// Moves every staged file into the output folder. After this the staging folder is gone.
  void commit();
  const std::string& outDir() const { return outDir_; }

 private:
  std::string outDir_;
  std::string stageDir_;
  std::vector<std::string> names_;
  bool committed_ = false;
};

}  // namespace blendmap::core
