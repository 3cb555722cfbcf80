// blendmap: the command line. See `blendmap --help`.

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "app/cli/commands.h"
#include "app/options/command_line.h"
#include "core/util/error.h"

namespace {

struct Command {
  const char* name;
  const char* help;
  int (*run)(const std::vector<std::string>& args);
};

const Command kCommands[] = {
    {"retarget", "solve a take on a rig and write labels, curves, a PC2 mesh cache and a report",
     blendmap::app::runRetarget},
    {"synth", "drive a rig with Live Link Face curves and write a marker take with ground truth",
     blendmap::app::runSynth},
    {"demo", "run the whole pipeline on the embedded demo rig and take", blendmap::app::runDemo},
    {"eval", "run takes x solvers x parameter sweeps and write result tables and plots", blendmap::app::runEval},
    {"fit-map", "make a marker map: align a take to the rig from a few landmarks and snap every marker",
     blendmap::app::runFitMap},
    {"export", "write a retarget's results for DCC tools: glTF with morph targets, Maya .anim, Live Link CSV, MDD",
     blendmap::app::runExport},
    {"batch", "retarget many takes (a manifest, folder or glob): resumable, one rig load, summary; Slurm shards",
     blendmap::app::runBatch},
    {"map", "marker maps: `map convert` carries a map from one export of a face to another by position",
     blendmap::app::runMap},
};

// The top level only chooses the command: each command parses the rest of the line with its own options (and its
// own --help), so the commands' apps are built only when they run.
int run(std::vector<std::string> args) {
  namespace options = blendmap::app::options;
  CLI::App app(
      "Retarget facial motion capture onto blendshape rigs by optimized local blendshape mapping\n"
      "(Ma, Fyffe & Debevec, SIGGRAPH 2008).",
      "blendmap");
  options::setSynopsis(app, "blendmap <command> [options]");
  app.footer("`blendmap <command> --help` lists a command's options.");
  app.set_version_flag("--version", "blendmap 0.1.0");
  for (const Command& c : kCommands) {
    CLI::App* sub = app.add_subcommand(c.name, c.help)->prefix_command()->group("commands");
    sub->set_help_flag();  // the command's own app answers --help
  }
  if (args.empty()) {
    std::cout << app.help();
    return 2;
  }
  if (args[0] == "help") {  // `blendmap help retarget` is `blendmap retarget --help`
    args.erase(args.begin());
    args.push_back("--help");
  }
  auto known = [&](const std::string& name) {
    for (const Command& c : kCommands)
      if (name == c.name) return true;
    return false;
  };
  if (args[0].rfind("-", 0) != 0 && !known(args[0])) {
    std::cerr << "blendmap: unknown command '" << args[0] << "'\n\n" << app.help();
    return 2;
  }
  if (!options::parseCommandLine(app, args)) return 0;
  for (const Command& c : kCommands) {
    CLI::App* sub = app.get_subcommand(c.name);
    if (sub->parsed()) return c.run(sub->remaining());
  }
  std::cerr << "blendmap: give a command\n\n" << app.help();
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace blendmap;
  try {
    return run(app::options::argsFrom(argc, argv, 1));
  } catch (const app::options::UsageError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const core::Cancelled&) {
    std::cerr << "blendmap: cancelled\n";
    return 130;
  } catch (const core::Error& e) {
    std::cerr << "blendmap: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "blendmap: out of memory (is the take or rig unexpectedly large?)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "blendmap: internal error: " << e.what() << "\n";
    return 3;
  }
}
