#include <CLI/CLI.hpp>
#include <iostream>

#include "app/cli/commands.h"
#include "app/cli/solve_options.h"
#include "app/options/command_line.h"
#include "core/pipeline/pipeline.h"

namespace blendmap::app {

int runRetarget(const std::vector<std::string>& args) {
  using namespace options;
  CLI::App a(
      "Retargets a marker take onto a blendshape rig by optimized local blendshape mapping (Ma, Fyffe & Debevec\n"
      "2008) and writes labels.csv, curves.csv, mesh.pc2 and report.json into the output folder, atomically.",
      "blendmap retarget");
  setSynopsis(a,
              "blendmap retarget --rig <rig> --take <take> [--map <map.csv>] [--solver bp|independent] [--ks X] "
              "[--kt Y]\n"
              "                         [--neutral-frame N] [--stable M1,M2,...] [--truth <truth.pc2>] --out <dir>");
  core::RetargetJob job;
  bool quiet = false;
  add(a, TextOption{"rig", "PATH", "rig folder of OBJs (one named *neutral*) or a rig.json manifest"}, job.rigPath);
  add(a, TextOption{"take", "PATH", "marker take: long CSV frame,marker,x,y,z; TRC; Maya ASCII .ma; C3D"},
      job.takePath);
  add(a, TextOption{"map", "PATH", "marker map CSV marker,vertex (without it markers must be named v<index>)"},
      job.mapPath);
  add(a, TextOption{"truth", "PATH", "ground-truth PC2 of the rig mesh (adds dense RMS and jitter ratio)"},
      job.truthPath);
  add(a, TextOption{"out", "DIR", "output folder (created; existing files of the same names are replaced)"},
      job.outDir);
  add(a, FlagOption{"quiet", "print nothing but errors"}, quiet);
  SolveOptionValues solve;
  declareSolveOptions(a, solve);
  if (!parseCommandLine(a, args)) return 0;
  readSolveOptions(a, solve, job);
  for (const char* name : {"rig", "take", "out"}) require(a, name);
  core::RetargetResult r = core::runRetargetJob(job);
  if (!quiet) {
    std::cout << r.summary;
    std::cout << "  wrote               " << job.outDir << "/{labels.csv, curves.csv, mesh.pc2, report.json}\n";
  }
  return 0;
}

}  // namespace blendmap::app
