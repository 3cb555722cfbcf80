#pragma once
// What each fuzz target does with one input, shared by the libFuzzer executables (fuzz_main.cpp, built with
// -DBLENDMAP_FUZZ=ON) and the regression test (regression_test.cpp, built in the normal test suite).
//
// A check writes the input bytes to a scratch folder (every reader takes a path), runs the reader on it and, when
// the reader accepts the input, hands the result to what consumes it in the app: a take is solved for a few frames
// on a small in-memory rig with the default BP (issue 10: a finite but absurd coordinate that a reader accepts
// crashes the solver), a rig is solved against a take made from its own poses, Live Link curves are bound to a rig,
// landmarks fit a map, a preset's or a session's solver parameters drive a short solve. The outcome for bad input
// is a core::Error, which checks let through to the caller; anything else (another exception, a sanitizer report,
// a crash, a hang) is a finding.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace blendmap::fuzz {

struct FuzzTarget {
  const char* name;       ///< the executable is fuzz_<name>; corpus and regressions live in fuzz/*/<name>/
  const char* extension;  ///< file extension the input is written with (some readers pick the format by it)
  /// Runs the reader (and its consumers) on `data`. Throws core::Error for input the reader rejects.
  void (*check)(std::string_view data);
};

/// Every target, in a fixed order.
const std::vector<FuzzTarget>& fuzzTargets();
/// The target called `name`, or nullptr.
const FuzzTarget* findFuzzTarget(const std::string& name);

/// The rig_folder target's input: files of a rig folder packed into one input, each starting at a line
///   `#file <name>` (the lines after it, up to the next such line, are the file) or a symbolic link
///   `#link <name> <target>` (target a name in the same folder). Input before the first such line, or an input
///   without any, is `neutral.obj`. Names are reduced to [A-Za-z0-9_.-] (at most 64 characters, no leading dot);
///   at most 16 entries.
struct PackedFile {
  std::string name;
  std::string text;        ///< contents (files)
  std::string linkTarget;  ///< non-empty: a symbolic link to this name
};
std::vector<PackedFile> unpackRigFolder(std::string_view data);
std::string packRigFolder(const std::vector<PackedFile>& files);

/// The rig_cache target's rig: a folder of a 3 x 3 grid neutral and two poses (created on first use, the same bytes
/// in every run, so the cache key in the seeds stays valid). The target writes its input as this rig's cache entry
/// and loads the rig through the cache: the result must be the rig loadRig parses, whatever the entry holds.
std::string rigCacheFuzzRig();

}  // namespace blendmap::fuzz
