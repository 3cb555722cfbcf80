#pragma once
// Parsing a command line with CLI11 the same way in `blendmap` and `blendmap-studio`: the same help layout, the same
// messages for unknown options, missing values and rejected values, and one exception type for all of them, which
// both programs turn into exit code 2.

#include <string>
#include <vector>

#include "core/util/error.h"

namespace CLI {
class App;
}  // namespace CLI

namespace blendmap::app::options {

/// A bad command line: an unknown option, a missing or rejected value. Exit code 2 in both programs.
class UsageError : public core::Error {
 public:
  using core::Error::Error;
};

/// Sets the help layout: `synopsis` (one or more "usage" lines) above the description and the options.
void setSynopsis(CLI::App& app, const std::string& synopsis);

/// Parses `args` (without the program name). Returns false when --help was asked (the help is then printed on
/// stdout); throws UsageError naming `app`'s name, the option and what it accepts otherwise.
bool parseCommandLine(CLI::App& app, const std::vector<std::string>& args);
/// argv[first..] as a vector, for parseCommandLine.
std::vector<std::string> argsFrom(int argc, char** argv, int first);

/// Throws UsageError "missing --name" (with the synopsis hint) unless the option was given.
void require(const CLI::App& app, const std::string& name);

}  // namespace blendmap::app::options
