#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "app/cli/commands.h"
#include "app/cli/export_formats.h"
#include "app/cli/progress.h"
#include "app/cli/rig_cache_options.h"
#include "app/cli/solve_options.h"
#include "app/options/command_line.h"
#include "core/export/retarget_folder.h"
#include "core/export/split_shapes.h"
#include "core/formats/rig_io.h"
#include "core/pipeline/pipeline.h"
#include "core/util/text_file.h"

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
  add(a,
      TextOption{"constraints", "PATH",
                 "artist constraints JSON: force a pose set, forbid poses or restrict them, for markers over frames "
                 "(core/model/label_constraints.h; bp and independent)"},
      job.constraintsPath);
  add(a, TextOption{"out", "DIR", "output folder (created; existing files of the same names are replaced)"},
      job.outDir);
  std::string exports;
  core::DccExportSettings exportSettings;
  add(a,
      TextOption{"export", "LIST",
                 "also write DCC files beside the results: comma-separated glb, anim, livelink, mdd (as `blendmap "
                 "export`; result.glb, result.anim, result_livelink.csv, result.mdd)"},
      exports);
  declareExportSettings(a, exportSettings);
  add(a, FlagOption{"quiet", "print nothing but errors (no progress either)"}, quiet);
  RigCacheValues cache;
  declareRigCacheOptions(a, cache);
  SolveOptionValues solve;
  declareSolveOptions(a, solve);
  if (!parseCommandLine(a, args)) return 0;
  readSolveOptions(a, solve, job);
  for (const char* name : {"rig", "take", "out"}) require(a, name);
  std::vector<std::string> formats;
  for (const std::string& f : core::splitFields(exports)) {
    if (f.empty()) continue;
    const auto& known = core::dccExportFormats();
    if (std::find(known.begin(), known.end(), f) == known.end())
      throw UsageError("--export: unknown format '" + f + "' (use glb, anim, livelink, mdd)");
    if (std::find(formats.begin(), formats.end(), f) == formats.end()) formats.push_back(f);
  }
  if (!exportSettings.split.empty()) {
    core::parseSplitSpec(exportSettings.split);  // a typo fails before the solve
    if (std::find(formats.begin(), formats.end(), "glb") == formats.end())
      throw UsageError("--split shapes go into the glb: add glb to --export");
  }
  job.rigCache = cache.options();
  ProgressReporter progress("retarget", "%", quiet);
  job.progress = [&](double x, const std::string& stage) { return progress.update(100.0 * x, 100.0, stage); };
  core::RetargetResult r = core::runRetargetJob(job);
  progress.finish();
  if (!quiet) {
    std::cout << r.summary;
    std::cout << "  wrote               " << job.outDir << "/{labels.csv, curves.csv, mesh.pc2, report.json}\n";
  }
  if (!formats.empty()) {
    // The results are in place; each export is written atomically beside them (a failed one leaves them intact).
    const core::RetargetFolder folder = core::readRetargetFolder(job.outDir);
    const core::Rig rig = core::loadRigCached(job.rigPath, {}, job.rigCache);
    for (const std::string& f : formats) {
      const std::string path = job.outDir + "/" + core::dccExportFileName(f);
      core::DccExportSettings settings = exportSettings;
      if (f != "glb") settings.split.clear();  // split shapes are the glb's; the other formats keep the rig curves
      const std::string what = core::exportRetargetFolder(folder, rig, f, path, settings);
      if (!quiet) std::cout << "  exported            " << path << " (" << what << ")\n";
    }
  }
  return 0;
}

}  // namespace blendmap::app
