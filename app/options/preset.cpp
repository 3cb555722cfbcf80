#include "app/options/preset.h"

#include <CLI/CLI.hpp>

#include "app/options/option_spec.h"
#include "core/util/error.h"
#include "core/util/json.h"

namespace blendmap::app::options {

namespace {

// The text an option would get on the command line for a JSON value. Numbers use the shortest form that reads back
// as the same double (6 for an integer option, not 6.0).
std::string valueText(const core::Json& value, const std::string& what, const CLI::Option& opt) {
  if (value.isNumber()) return formatNumber(value.asNumber());
  if (value.isString()) return value.asString(what);
  throw core::Error(what + " must be a number or a string, as on the command line (" + opt.get_name() + " " +
                    opt.get_option_text() + ")");
}

}  // namespace

void applyPreset(CLI::App& app, const std::string& path) {
  using core::Error;
  const core::Json preset = core::Json::parseFile(path);
  if (!preset.isObject()) throw Error(path + ": a preset is a JSON object of option names and values");
  for (const auto& [key, value] : preset.asObject()) {
    if (key == "description") continue;
    const std::string what = path + ": \"" + key + "\"";
    CLI::Option* opt = key == "preset" || key == "help" ? nullptr : app.get_option_no_throw("--" + key);
    if (!opt) throw Error(what + " is not an option of " + app.get_name());
    if (opt->count() > 0) continue;      // the command line wins
    if (opt->get_expected_max() == 0) {  // a flag
      if (!value.asBool(what + " (true or false)")) continue;
      opt->add_result(std::string("true"));
    } else {
      opt->add_result(valueText(value, what, *opt));
    }
    try {
      opt->run_callback();
    } catch (const CLI::ParseError& e) {
      // "--damping: must be ..." from the validator; the preset's key replaces the option's name.
      std::string message = e.what();
      const size_t colon = message.find(": ");
      if (colon != std::string::npos) message = message.substr(colon + 2);
      throw Error(what + " " + message);
    }
  }
}

}  // namespace blendmap::app::options
