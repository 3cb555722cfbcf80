// blendmap: the command line. See `blendmap --help`.

#include <cstring>
#include <iostream>
#include <string>

#include "app/cli/commands.h"
#include "core/util/error.h"

namespace {
const char* kUsage =
    "blendmap: retarget facial motion capture onto blendshape rigs by optimized local blendshape mapping\n"
    "(Ma, Fyffe & Debevec, SIGGRAPH 2008).\n\n"
    "usage: blendmap <command> [options]\n\n"
    "commands:\n"
    "  retarget   solve a take on a rig and write labels, curves, a PC2 mesh cache and a report\n"
    "  synth      drive a rig with Live Link Face curves and write a marker take with ground truth\n"
    "  demo       run the whole pipeline on the embedded demo rig and take\n"
    "  eval       run takes x solvers x parameter sweeps and write result tables and plots\n"
    "  fit-map    make a marker map: align a take to the rig from a few landmarks and snap every marker\n\n"
    "`blendmap <command> --help` lists a command's options.\n";

int run(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    if (argc >= 3 && !std::strcmp(argv[1], "help")) {
      char* args[] = {argv[0], argv[2], const_cast<char*>("--help")};
      return run(3, args);
    }
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  try {
    if (cmd == "retarget") return blendmap::app::runRetarget(argc, argv);
    if (cmd == "synth") return blendmap::app::runSynth(argc, argv);
    if (cmd == "demo") return blendmap::app::runDemo(argc, argv);
    if (cmd == "eval") return blendmap::app::runEval(argc, argv);
    if (cmd == "fit-map") return blendmap::app::runFitMap(argc, argv);
    if (cmd == "--version") {
      std::cout << "blendmap 0.1.0\n";
      return 0;
    }
    std::cerr << "blendmap: unknown command '" << cmd << "'\n\n" << kUsage;
    return 2;
  } catch (const blendmap::core::Cancelled&) {
    std::cerr << "blendmap: cancelled\n";
    return 130;
  } catch (const blendmap::core::Error& e) {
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
}  // namespace

int main(int argc, char** argv) {
  return run(argc, argv);
}
