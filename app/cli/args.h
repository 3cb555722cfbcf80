#pragma once
// A small, strict command-line parser for the `blendmap` subcommands.
//
// Options are declared with their help text, so `--help` is generated from the same table that parses. Unknown
// options, missing values and malformed numbers are errors that name the option and say what is expected.

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace blendmap::app {

class Args {
 public:
  Args(std::string command, std::string synopsis, std::string description);

  /// Declares an option taking a value (`--name VALUE`), or a flag when `value` is empty.
  Args& option(const std::string& name, const std::string& value, const std::string& help,
               const std::string& defaultText = "");
  /// Parses argv[first..]; throws core::Error on anything unexpected. Returns false when --help was asked.
  bool parse(int argc, char** argv, int first);
  std::string help() const;
  /// Fills options not given on the command line from a preset JSON object ({"ks": 0.2, "solver": "bp", ...}).
  /// Unknown keys are an error naming the preset file.
  void applyPreset(const std::string& path);

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string str(const std::string& name, const std::string& fallback = "") const;
  /// The value as a number; errors name the option. `min`/`max` bound it.
  double number(const std::string& name, double fallback, double min, double max) const;
  long integer(const std::string& name, long fallback, long min, long max) const;
  /// Required value: error "missing --name" with the synopsis.
  std::string required(const std::string& name) const;

 private:
  struct Option {
    std::string name, value, help, defaultText;
  };
  std::string command_, synopsis_, description_;
  std::vector<Option> options_;
  std::map<std::string, std::string> values_;
};

}  // namespace blendmap::app
