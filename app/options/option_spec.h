#pragma once
// One declaration per command-line option, shared by `blendmap` and `blendmap-studio`.
//
// An option spec names the option, its value placeholder, its default, the range it accepts and its help text; the
// add() functions declare it on a CLI11 app bound to a variable (which they set to the default), with a validator
// built from the same range. A limit written here is therefore enforced identically by every program that declares
// the option, on the command line and in presets (preset.h runs the same validators), and printed by --help.
//
// Numbers are read strictly: decimal only (`0x10`, `inf`, `nan`, `1e999`, `3abc` and surrounding spaces are
// rejected, where strtod would take them), integers without a fraction or exponent, every value inside its closed
// range. Messages name the option and the range: "--ks must be a number in [0, 1000000] (got '0x10')".

#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace blendmap::app::options {

/// A real-valued option accepting the closed range [min, max].
struct RealOption {
  const char* name;                   ///< long name without the dashes ("ks")
  const char* value;                  ///< placeholder in the help ("X")
  double fallback;                    ///< default when neither the command line nor a preset gives it
  double min, max;                    ///< accepted closed range
  const char* help;                   ///< one line for --help
  const char* defaultText = nullptr;  ///< the default as --help shows it (nullptr: the number)
};

/// An integer option accepting the closed range [min, max].
struct IntOption {
  const char* name;
  const char* value;
  long long fallback;
  long long min, max;
  const char* help;
  const char* defaultText = nullptr;
};

/// An option taking one of a fixed list of words. `choices` come from the enum's own name table where there is one.
struct ChoiceOption {
  const char* name;
  std::string fallback;              ///< "" when the default depends on other options (see defaultText)
  std::vector<std::string> choices;  ///< listed in --help and in messages
  const char* help;
  const char* defaultText = nullptr;      ///< the default as --help shows it (nullptr: `fallback`)
  std::vector<std::string> aliases = {};  ///< also accepted, not listed (older spellings)
};

/// A free-form value (a path, a list); `defaultText` only documents what happens without it.
struct TextOption {
  const char* name;
  const char* value;
  const char* help;
  const char* defaultText = nullptr;
};

/// A flag without a value.
struct FlagOption {
  const char* name;
  const char* help;
};

/// "" when `text` is a decimal number in [min, max], else what is wrong: "must be a number in [0, 1] (got 'x')".
std::string checkReal(const std::string& text, double min, double max);
/// "" when `text` is a decimal integer in [min, max], else "must be an integer in [1, 10000] (got '0x10')".
std::string checkInteger(const std::string& text, long long min, long long max);
/// The value of a text that passed checkReal / checkInteger.
double toReal(const std::string& text);
long long toInteger(const std::string& text);
/// A bound as the messages print it: 0.999, 1000000, 1e-06.
std::string formatNumber(double v);

// Declare an option on `app` bound to `target`, which is set to the default. Each returns the CLI11 option (for
// count(): given on the command line or by a preset).
CLI::Option* add(CLI::App& app, const RealOption& spec, double& target);
CLI::Option* add(CLI::App& app, const IntOption& spec, int& target);  ///< the range must fit an int
CLI::Option* add(CLI::App& app, const IntOption& spec, long long& target);
CLI::Option* add(CLI::App& app, const ChoiceOption& spec, std::string& target);
CLI::Option* add(CLI::App& app, const TextOption& spec, std::string& target);
CLI::Option* add(CLI::App& app, const FlagOption& spec, bool& target);

}  // namespace blendmap::app::options
