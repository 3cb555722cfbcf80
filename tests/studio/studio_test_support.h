#pragma once
// What the studio logic tests share: a temporary folder removed afterwards, and StudioOptions that load documents and
// solve on the calling thread, so a test sees every effect of an action as soon as it returns.

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <system_error>

#include "app/studio/studio_app.h"

namespace blendmap::studio::test {

/// A fresh folder under the system temp directory, unique per process and object, removed with its contents.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() / ("blendmap-studio-test-" + std::to_string(::getpid()) + "-" +
                                                     std::to_string(reinterpret_cast<uintptr_t>(this)));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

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
