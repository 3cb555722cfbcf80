#pragma once
// --rig-cache DIR and --no-rig-cache, for every command that loads a rig (formats/rig_cache.h).

#include <string>

#include "core/formats/rig_cache.h"

namespace CLI {
class App;
}  // namespace CLI

namespace blendmap::app {

struct RigCacheValues {
  std::string dir;        ///< --rig-cache (empty: the default folder)
  bool disabled = false;  ///< --no-rig-cache
  /// The cache the command uses: --no-rig-cache none, --rig-cache DIR, else core::defaultRigCacheDir().
  core::RigCacheOptions options() const;
};

/// Declares --rig-cache and --no-rig-cache on `app`, bound to `values`.
void declareRigCacheOptions(CLI::App& app, RigCacheValues& values);

}  // namespace blendmap::app
