#pragma once
// What the studio logic tests share (besides tests/support): StudioOptions that load documents and
// solve on the calling thread, so a test sees every effect of an action as soon as it returns.

#include <filesystem>

#include "app/studio/studio_app.h"
#include "support/test_support.h"

namespace blendmap::studio::test {

using blendmap::test::TempDir;  ///< tests/support/test_support.h

/// Synchronous loading and solving, settings kept under `config`, no autosave during a test.
inline StudioOptions synchronousOptions(const std::filesystem::path& config) {
  StudioOptions o;
  o.synchronousLoad = true;
  o.scheduler.background = false;
  o.persistent = true;
  o.configDir = config.string();
  o.autosaveSeconds = 1e9;
  return o;
}

}  // namespace blendmap::studio::test
