#include "app/options/option_spec.h"

#include <CLI/CLI.hpp>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace blendmap::app::options {

namespace {

bool isDigit(char c) {
  return c >= '0' && c <= '9';
}

// [+-]? digits ( . digits? )? | [+-]? . digits, then ( [eE] [+-]? digits )?: what a person types for a number. The
// grammar leaves out what strtod accepts beyond it (hex, inf, nan, leading spaces), so those are not numbers here.
bool isDecimal(const std::string& s) {
  size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  size_t digits = 0;
  while (i < s.size() && isDigit(s[i])) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && isDigit(s[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    size_t exponent = 0;
    while (i < s.size() && isDigit(s[i])) ++i, ++exponent;
    if (exponent == 0) return false;
  }
  return i == s.size();
}

bool isInteger(const std::string& s) {
  size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  if (i == s.size()) return false;
  for (; i < s.size(); ++i)
    if (!isDigit(s[i])) return false;
  return true;
}

std::string got(const std::string& text) {
  return " (got '" + text + "')";
}

std::string withDefault(const char* help, const std::string& range, const std::string& def) {
  std::string out = help;
  if (!range.empty()) out += ", " + range;
  if (!def.empty()) out += " [" + def + "]";
  return out;
}

CLI::Option* finish(CLI::Option* opt, const char* value, const std::string& description) {
  opt->option_text(value ? std::string(value) : std::string())
      ->description(description)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // as before CLI11: a repeated option's last value wins
  return opt;
}

}  // namespace

std::string formatNumber(double v) {
  // The shortest text that reads back as `v`: positional where that stays short (1000000, 0.0001), else with an
  // exponent (1e+20).
  char buf[512];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  if (r.ec == std::errc() && r.ptr - buf <= 12) return std::string(buf, r.ptr);
  r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string checkReal(const std::string& text, double min, double max) {
  const std::string wanted = "must be a number in [" + formatNumber(min) + ", " + formatNumber(max) + "]";
  if (!isDecimal(text)) return wanted + got(text);
  errno = 0;
  const double v = std::strtod(text.c_str(), nullptr);
  if (errno == ERANGE || !std::isfinite(v) || v < min || v > max) return wanted + got(text);
  return "";
}

std::string checkInteger(const std::string& text, long long min, long long max) {
  const std::string wanted = "must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!isInteger(text)) return wanted + got(text);
  errno = 0;
  const long long v = std::strtoll(text.c_str(), nullptr, 10);
  if (errno == ERANGE || v < min || v > max) return wanted + got(text);
  return "";
}

double toReal(const std::string& text) {
  return std::strtod(text.c_str(), nullptr);
}

long long toInteger(const std::string& text) {
  return std::strtoll(text.c_str(), nullptr, 10);
}

CLI::Option* add(CLI::App& app, const RealOption& spec, double& target) {
  target = spec.fallback;
  const double min = spec.min, max = spec.max;
  // Bound to a string callback, not to the double, so that CLI11's own conversion (which reads hex and inf) never
  // sees the text: the value is the one checkReal accepted.
  CLI::Option* opt = app.add_option_function<std::string>(std::string("--") + spec.name,
                                                          [&target](const std::string& v) { target = toReal(v); });
  opt->check(CLI::Validator([min, max](std::string& v) { return checkReal(v, min, max); }, ""));
  const std::string range = "in [" + formatNumber(min) + ", " + formatNumber(max) + "]";
  return finish(opt, spec.value,
                withDefault(spec.help, range, spec.defaultText ? spec.defaultText : formatNumber(spec.fallback)));
}

CLI::Option* add(CLI::App& app, const IntOption& spec, long long& target) {
  target = spec.fallback;
  const long long min = spec.min, max = spec.max;
  CLI::Option* opt = app.add_option_function<std::string>(std::string("--") + spec.name,
                                                          [&target](const std::string& v) { target = toInteger(v); });
  opt->check(CLI::Validator([min, max](std::string& v) { return checkInteger(v, min, max); }, ""));
  const std::string range = "in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return finish(opt, spec.value,
                withDefault(spec.help, range, spec.defaultText ? spec.defaultText : std::to_string(spec.fallback)));
}

CLI::Option* add(CLI::App& app, const IntOption& spec, int& target) {
  if (spec.min < INT_MIN || spec.max > INT_MAX)
    throw std::logic_error(std::string("--") + spec.name + ": range beyond int");
  target = static_cast<int>(spec.fallback);
  const long long min = spec.min, max = spec.max;
  CLI::Option* opt = app.add_option_function<std::string>(
      std::string("--") + spec.name, [&target](const std::string& v) { target = static_cast<int>(toInteger(v)); });
  opt->check(CLI::Validator([min, max](std::string& v) { return checkInteger(v, min, max); }, ""));
  const std::string range = "in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return finish(opt, spec.value,
                withDefault(spec.help, range, spec.defaultText ? spec.defaultText : std::to_string(spec.fallback)));
}

CLI::Option* add(CLI::App& app, const ChoiceOption& spec, std::string& target) {
  target = spec.fallback;
  std::string list, placeholder;
  for (size_t i = 0; i < spec.choices.size(); ++i) {
    list += (i ? ", " : "") + spec.choices[i];
    placeholder += (i ? "|" : "") + spec.choices[i];
  }
  std::vector<std::string> choices = spec.choices;
  choices.insert(choices.end(), spec.aliases.begin(), spec.aliases.end());
  CLI::Option* opt = app.add_option(std::string("--") + spec.name, target);
  opt->check(CLI::Validator(
      [choices, list](std::string& v) {
        for (const auto& c : choices)
          if (v == c) return std::string();
        return "must be one of " + list + got(v);
      },
      ""));
  return finish(opt, placeholder.c_str(),
                withDefault(spec.help, "", spec.defaultText ? spec.defaultText : spec.fallback));
}

CLI::Option* add(CLI::App& app, const TextOption& spec, std::string& target) {
  CLI::Option* opt = app.add_option(std::string("--") + spec.name, target);
  return finish(opt, spec.value, withDefault(spec.help, "", spec.defaultText ? spec.defaultText : ""));
}

CLI::Option* add(CLI::App& app, const FlagOption& spec, bool& target) {
  target = false;
  CLI::Option* opt = app.add_flag(std::string("--") + spec.name, target);
  return finish(opt, nullptr, spec.help);
}

}  // namespace blendmap::app::options
