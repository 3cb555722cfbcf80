#pragma once
// Helpers shared by the test suites: temporary folders, running the CLI, locating ../shared/data.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/util/error.h"

namespace blendmap::test {

/// A shared read-only copy of `value`, for APIs that share ownership of a rig or take (core::Retargeter).
template <class T>
std::shared_ptr<const T> shared(T value) {
  return std::make_shared<const T>(std::move(value));
}

/// A fresh empty folder under the system temp dir, removed when the object goes away.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "blendmap-test");
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::string str(const std::string& child = "") const {
    return child.empty() ? path_.string() : (path_ / child).string();
  }
  /// Writes `text` (bytes as they are) to the file `name` in this folder and returns its path.
  std::string write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

/// The bytes of a file ("" when it cannot be read: the caller's EXPECT says what was wanted).
std::string slurp(const std::filesystem::path& path);
/// Writes `bytes` to a file as they are (not atomically: for fixtures).
void spit(const std::filesystem::path& path, const std::string& bytes);

struct CommandResult {
  int exitCode = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs the built `blendmap` CLI with the given argument string (shell-quoted by the caller).
CommandResult runCli(const std::string& args);
/// Runs the built `blendmap-studio` without a display (so it never opens a window: arguments it accepts end in exit
/// code 3, "no display"); exitCode -1 with an explanation when the studio is not built (BLENDMAP_BUILD_STUDIO off).
CommandResult runStudioWithoutDisplay(const std::string& args);
/// Whether runStudioWithoutDisplay has a studio to run.
bool haveStudio();
/// Path of the built `blendmap` CLI (for commands that wrap it, e.g. in `unshare`).
std::string cliPath();
/// Runs any shell command, capturing stdout+stderr.
CommandResult runCommand(const std::string& command);

/// Makes the README's worked-example take in `outDir` with `blendmap synth`: ICT-FaceKit driven by the real Live Link
/// recording, 100 markers on face vertices 0-9408, 0.3 mm noise, 1% occlusion, head motion, a millimetre take
/// (method.md's table). `data` is sharedDataDir().
CommandResult synthWorkedExample(const std::string& data, const std::string& outDir);

/// ../shared/data (or $BLENDMAP_SHARED_DATA), or "" when absent (tests then GTEST_SKIP with a message).
std::string sharedDataDir();
/// Path of the project's source tree.
std::string sourceDir();

/// The message of the core::Error that `f()` throws, or "" when it throws none (bad-input tests check the wording).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

/// Names of the regular files in a folder (sorted), to check that failed commands write nothing.
std::vector<std::string> listFiles(const std::filesystem::path& dir);

}  // namespace blendmap::test
