#include "app/cli/rig_cache_options.h"

#include <CLI/CLI.hpp>

#include "app/options/option_spec.h"

namespace blendmap::app {

core::RigCacheOptions RigCacheValues::options() const {
  core::RigCacheOptions o;
  if (!disabled) o.dir = dir.empty() ? core::defaultRigCacheDir() : dir;
  return o;
}

void declareRigCacheOptions(CLI::App& app, RigCacheValues& values) {
  using namespace options;
  add(app,
      TextOption{"rig-cache", "DIR",
                 "folder of parsed rigs, keyed by the rig files' contents (a second load of a rig is one file read)",
                 "$BLENDMAP_CACHE_DIR, $XDG_CACHE_HOME/blendmap or ~/.cache/blendmap"},
      values.dir);
  add(app, FlagOption{"no-rig-cache", "parse the rig's files every time (neither read nor write the rig cache)"},
      values.disabled);
}

}  // namespace blendmap::app
