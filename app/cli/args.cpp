#include "app/cli/args.h"

#include <cmath>
#include <cstdlib>

#include "core/retarget/solve_limits.h"
#include "core/util/error.h"
#include "core/util/json.h"
#include "core/util/text_file.h"

namespace blendmap::app {

using core::Error;

Args::Args(std::string command, std::string synopsis, std::string description)
    : command_(std::move(command)), synopsis_(std::move(synopsis)), description_(std::move(description)) {}

Args& Args::option(const std::string& name, const std::string& value, const std::string& help,
                   const std::string& defaultText) {
  options_.push_back({name, value, help, defaultText});
  return *this;
}

bool Args::parse(int argc, char** argv, int first) {
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") return false;
    if (a.rfind("--", 0) != 0)
      throw Error("blendmap " + command_ + ": unexpected argument '" + a + "' (options start with --; see blendmap " +
                  command_ + " --help)");
    std::string name = a.substr(2), value;
    const size_t eq = name.find('=');
    bool inlineValue = false;
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inlineValue = true;
    }
    const Option* opt = nullptr;
    for (const auto& o : options_)
      if (o.name == name) opt = &o;
    if (!opt) {
      std::string hint;
      for (const auto& o : options_)
        if (o.name.find(name) != std::string::npos || name.find(o.name) != std::string::npos) hint = o.name;
      throw Error("blendmap " + command_ + ": unknown option --" + name +
                  (hint.empty() ? "" : " (did you mean --" + hint + "?)") + "; see blendmap " + command_ + " --help");
    }
    if (opt->value.empty()) {
      if (inlineValue) throw Error("blendmap " + command_ + ": --" + name + " takes no value");
      values_[name] = "1";
      continue;
    }
    if (!inlineValue) {
      if (i + 1 >= argc) throw Error("blendmap " + command_ + ": --" + name + " needs a value (" + opt->value + ")");
      value = argv[++i];
    }
    values_[name] = value;
  }
  return true;
}

std::string Args::help() const {
  std::string out = "usage: " + synopsis_ + "\n\n" + description_ + "\n\noptions:\n";
  for (const auto& o : options_) {
    std::string left = "  --" + o.name + (o.value.empty() ? "" : " " + o.value);
    if (left.size() < 28)
      left.append(28 - left.size(), ' ');
    else
      left += "\n" + std::string(28, ' ');
    out += left + o.help;
    if (!o.defaultText.empty()) out += " [" + o.defaultText + "]";
    out += "\n";
  }
  out += "  --help                    this text\n";
  return out;
}

void Args::applyPreset(const std::string& path) {
  const core::Json preset = core::Json::parseFile(path);
  if (!preset.isObject()) throw Error(path + ": a preset is a JSON object of option names and values");
  for (const auto& [key, value] : preset.asObject()) {
    if (key == "description") continue;
    const Option* opt = nullptr;
    for (const auto& o : options_)
      if (o.name == key) opt = &o;
    if (!opt || key == "preset") throw Error(path + ": \"" + key + "\" is not an option of blendmap " + command_);
    if (values_.count(key)) continue;  // the command line wins
    if (opt->value.empty()) {
      if (value.asBool(path + ": \"" + key + "\"")) values_[key] = "1";
    } else if (value.isNumber()) {
      values_[key] = value.dump(-1);
    } else {
      values_[key] = value.asString(path + ": \"" + key + "\"");
    }
  }
}

std::string Args::str(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

double Args::number(const std::string& name, double fallback, double min, double max) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  double v;
  if (!core::parseDouble(it->second, v))
    throw Error("blendmap " + command_ + ": --" + name + " must be a number (got '" + it->second + "')");
  if (v < min || v > max)
    throw Error("blendmap " + command_ + ": --" + name + " = " + it->second + " is out of range " +
                core::ValueRange{min, max}.text());
  return v;
}

long Args::integer(const std::string& name, long fallback, long min, long max) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  long v;
  if (!core::parseInt(it->second, v))
    throw Error("blendmap " + command_ + ": --" + name + " must be an integer (got '" + it->second + "')");
  if (v < min || v > max)
    throw Error("blendmap " + command_ + ": --" + name + " = " + it->second + " is out of range [" +
                std::to_string(min) + ", " + std::to_string(max) + "]");
  return v;
}

std::string Args::required(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end() || it->second.empty())
    throw Error("blendmap " + command_ + ": missing --" + name + "\nusage: " + synopsis_);
  return it->second;
}

}  // namespace blendmap::app
