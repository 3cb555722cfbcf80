#pragma once
// The `blendmap` subcommands. Each returns the process exit code; errors are thrown as core::Error and reported by
// main() as "blendmap: <message>" with exit code 1 (2 for usage errors).

namespace blendmap::app {

int runRetarget(int argc, char** argv);
int runSynth(int argc, char** argv);
int runDemo(int argc, char** argv);
int runEval(int argc, char** argv);
int runFitMap(int argc, char** argv);

}  // namespace blendmap::app
