#include <iostream>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/solve_options.h"
#include "core/pipeline/pipeline.h"

namespace blendmap::app {

int runRetarget(int argc, char** argv) {
  Args a("retarget",
         "blendmap retarget --rig <rig> --take <take> [--map <map.csv>] [--solver bp|independent] [--ks X] [--kt Y]\n"
         "                         [--neutral-frame N] [--stable M1,M2,...] [--truth <truth.pc2>] --out <dir>",
         "Retargets a marker take onto a blendshape rig by optimized local blendshape mapping (Ma, Fyffe & Debevec\n"
         "2008) and writes labels.csv, curves.csv, mesh.pc2 and report.json into the output folder, atomically.");
  a.option("rig", "PATH", "rig folder of OBJs (one named *neutral*) or a rig.json manifest")
      .option("take", "PATH", "marker take: long CSV frame,marker,x,y,z; TRC; Maya ASCII .ma; C3D")
      .option("map", "PATH", "marker map CSV marker,vertex (without it markers must be named v<index>)")
      .option("truth", "PATH", "ground-truth PC2 of the rig mesh (adds dense RMS and jitter ratio)")
      .option("out", "DIR", "output folder (created; existing files of the same names are replaced)")
      .option("quiet", "", "print nothing but errors");
  declareSolveOptions(a);
  if (!a.parse(argc, argv, 2)) {
    std::cout << a.help();
    return 0;
  }
  core::RetargetJob job;
  job.rigPath = a.required("rig");
  job.takePath = a.required("take");
  job.mapPath = a.str("map");
  job.truthPath = a.str("truth");
  job.outDir = a.required("out");
  readSolveOptions(a, job);
  core::RetargetResult r = core::runRetargetJob(job);
  if (!a.has("quiet")) {
    std::cout << r.summary;
    std::cout << "  wrote               " << job.outDir << "/{labels.csv, curves.csv, mesh.pc2, report.json}\n";
  }
  return 0;
}

}  // namespace blendmap::app
