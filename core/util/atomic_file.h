#pragma once
// Atomic writes: nothing a user made is ever left half-written, and the files of one run commit as a set.
//
// `writeFileAtomic` writes to a temporary file beside the target and renames it over the target, so a reader sees
// the old file or the new one, never a torn one.
//
// `OutputStaging` does the same for a set of files that belong together (a retarget's labels, curves, cache and
// report): a reader of the output folder sees all the old files or all the new ones, never a mix, also when the run
// is killed at any point. Every file is written into a hidden staging folder; `commit()` then makes the whole set
// visible in one atomic step:
//  - Swap (the usual case): the staging folder is a sibling of the output folder, `.<out>.staging-<id>`, on the same
//    file system. At commit, files of the output folder that this run does not write (a user's notes, other
//    subfolders) are hard-linked into it (copied where links are impossible), and the two folders are exchanged with
//    renameat2(RENAME_EXCHANGE); the old folder, now at the staging path, is removed. A fresh output folder is
//    simply the staging folder renamed. Where the file system cannot exchange (EINVAL/ENOSYS), the old folder is
//    renamed aside and the new one renamed in: a reader may then briefly find no folder, but never a mix.
//  - Versioned, in place: when the output folder is a mount point (a container volume; renaming it fails with
//    EXDEV or EBUSY), holds a nested mount or a FIFO/device that cannot be carried over, or its parent is not
//    writable, each set goes into a version folder inside it, `<out>/.blendmap-set-<id>/`, and
//    `<out>/.blendmap-current` is a symlink to the current version, replaced atomically by a rename. Each output name
//    at the top, `<out>/labels.csv`, is a symlink to `.blendmap-current/labels.csv`, so paths stay the same and every
//    path resolves into one version. Files a run does not write are hard-linked from the previous version. Once a
//    folder holds `.blendmap-current` it keeps this layout.
// Either way a reader that opens the folder (or resolves its paths) at one instant sees one set; a reader that
// opens labels.csv before a commit and report.json after it sees two sets, as it would with any scheme.
//
// A staging folder is locked (flock) by the process writing it. A run that is killed leaves its staging folder (or,
// after an exchange, the old folder) unlocked; the next OutputStaging for the same output folder removes every
// unlocked staging folder it finds, and unlocked versions that are not current. On failure or destruction without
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

/// Creates `dir` (and its parents) if needed and checks a file can be written in it, so a command that writes
/// several files one by one (eval) fails before its work with a clear Error, not after it.
void prepareOutputFolder(const std::string& dir);

/// True when `a` and `b` name the same file (or would: their absolute, normalised paths are equal).
bool samePath(const std::string& a, const std::string& b);

class OutputStaging {
 public:
  /// `outDir` is created on commit if it does not exist. Throws if it exists and is not a folder, or if its parent
  /// does not exist. Removes stale staging folders of earlier, killed runs.
  explicit OutputStaging(std::string outDir);
  ~OutputStaging();
  OutputStaging(const OutputStaging&) = delete;
  OutputStaging& operator=(const OutputStaging&) = delete;

  /// Writes one file (a plain name, no folders) into the staging folder.
  void write(const std::string& name, const std::string& bytes);
  void write(const std::string& name, const std::function<void(std::ostream&)>& writer);
  /// Makes every staged file visible in the output folder at once (see above). After this the staging folder is
  /// gone. Throws Error, leaving the output folder as it was, when a staged name is a folder there.
  void commit();
  const std::string& outDir() const { return outDir_; }
  /// The folder files are staged in (for tests).
  const std::string& stageDir() const { return stageDir_; }
  /// Whether this output uses the versioned in-place layout (for tests).
  bool versioned() const { return versioned_; }

 private:
  void createStage(const std::string& dir);
  void removeStage();
  void commitSwap();
  void commitVersioned();
  /// Moves the staged files from the sibling staging folder into a new version folder inside the output folder.
  void restageInPlace();

  std::string outDir_;    ///< as given
  std::string target_;    ///< the output folder's absolute path (a symlink to a folder resolved)
  std::string stageDir_;  ///< absolute
  int lockFd_ = -1;       ///< flock on the staging folder while this object owns it
  bool versioned_ = false;
  std::vector<std::string> names_;
  bool committed_ = false;
};

}  // namespace blendmap::core
