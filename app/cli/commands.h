#pragma once
// The `blendmap` subcommands. Each takes the arguments after the command's name and returns the process exit code;
// a bad command line throws options::UsageError (exit code 2), other errors core::Error (exit code 1), reported by
// main() as "blendmap: <message>".

#include <string>
#include <vector>

namespace blendmap::app {

int runRetarget(const std::vector<std::string>& args);
int runSynth(const std::vector<std::string>& args);
int runDemo(const std::vector<std::string>& args);
int runEval(const std::vector<std::string>& args);
int runFitMap(const std::vector<std::string>& args);
int runExport(const std::vector<std::string>& args);
int runMap(const std::vector<std::string>& args);
int runBatch(const std::vector<std::string>& args);

}  // namespace blendmap::app
