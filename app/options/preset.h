#pragma once
// Presets: a JSON object of option names and values (assets/presets/*.json), applied under the command line.
//
// {"description": "...", "solver": "bp", "ks": 0.1, "cold-start": true}
//
// A key is an option's long name; options given on the command line win. Each value goes through the option's own
// validator (option_spec.h), so a preset is held to the same ranges as the command line, but a bad value is the
// preset's fault, not the command line's: the error (core::Error, exit code 1) names the preset file, the key and
// what the option accepts, e.g. `fast.json: "damping" must be a number in [0, 0.999] (got 5)`.

#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace blendmap::app::options {

/// Applies the preset file `path` to the options of `app` that were not given (call after parseCommandLine). Unknown
/// keys, values of the wrong JSON type and rejected values throw core::Error naming `path` and the key.
void applyPreset(CLI::App& app, const std::string& path);

}  // namespace blendmap::app::options
