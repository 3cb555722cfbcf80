#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "app/cli/commands.h"
#include "app/cli/progress.h"
#include "app/cli/rig_cache_options.h"
#include "app/eval/eval_figures.h"
#include "app/eval/eval_report.h"
#include "app/eval/eval_takes.h"
#include "app/eval/eval_variants.h"
#include "app/eval/face_render.h"
#include "app/options/command_line.h"
#include "app/options/option_spec.h"
#include "core/formats/rig_io.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::app {

int runEval(const std::vector<std::string>& args) {
  using namespace options;
  CLI::App a(
      "Runs takes x solvers x a parameter sweep in process and writes results/*.md tables, a runs CSV and PNG\n"
      "plots (see results/README.md for the commands that regenerate the committed results).",
      "blendmap eval");
  setSynopsis(
      a, "blendmap eval --rig <ict-facekit> [--livelink <take.csv>] [--animface <dir> --map <map.csv>] --out <dir>");
  std::string rigPath, livelink, animface, map = "assets/maps/animface_ict.csv", takePath, takeMap, takeTruth,
                                           takeOptions, takeName = "take", takeTitle, takesList, variantsPath, only,
                                           featuredList, outDir;
  int stride = 1, holdout = 5;
  bool noFigures = false, quiet = false;
  add(a, TextOption{"rig", "PATH", "rig folder (ICT-FaceKit)"}, rigPath);
  add(a, TextOption{"livelink", "PATH", "Live Link Face CSV: adds the ICT-FaceKit + Live Link take (ground truth)"},
      livelink);
  add(a, TextOption{"animface", "DIR", "folder with JawMoCap.ma and EyebrowsMoCap.ma: adds the AnimFace takes"},
      animface);
  add(a, TextOption{"map", "PATH", "marker map of the AnimFace markers on the rig", "assets/maps/animface_ict.csv"},
      map);
  add(a,
      TextOption{"take", "PATH", "any other take file (markers v<index> or --take-map), named 'take' in the results"},
      takePath);
  add(a, TextOption{"take-map", "PATH", "marker map for --take"}, takeMap);
  add(a, TextOption{"take-truth", "PATH", "truth PC2 for --take (dense RMS)"}, takeTruth);
  add(a,
      TextOption{"take-name", "NAME", "name of --take in the results (file names: letters, digits, _ and -)", "take"},
      takeName);
  add(a, TextOption{"take-title", "TEXT", "heading of --take in the results", "its path"}, takeTitle);
  add(a, TextOption{"take-options", "OPTIONS", "retarget options every variant gets on --take (e.g. \"--holdout 4\")"},
      takeOptions);
  add(a, TextOption{"takes", "LIST", "comma-separated subset of ict,ict_holdout,jaw,eyebrows", "all that are given"},
      takesList);
  add(a,
      TextOption{"variants", "PATH", "variants file (family ; name ; sweep ; options per line)", "the built-in list"},
      variantsPath);
  add(a, TextOption{"only", "LIST", "comma-separated families to run (e.g. \"bp,global,global reg off\")", "all"},
      only);
  add(a, IntOption{"stride", "N", 1, 1, 1000, "AnimFace: keep every N-th frame"}, stride);
  add(a, IntOption{"holdout", "K", 5, 2, 1000, "AnimFace (and ict_holdout): hide every K-th marker"}, holdout);
  add(a,
      TextOption{"featured", "LIST", "variants (names) shown over time and side by side",
                 "independent, bp k=0.1, the best global and the best other local variant"},
      featuredList);
  add(a, FlagOption{"no-figures", "write the tables only"}, noFigures);
  add(a, TextOption{"out", "DIR", "output folder for the tables, CSV and plots"}, outDir);
  add(a, FlagOption{"quiet", "print nothing but errors (no progress either)"}, quiet);
  RigCacheValues cache;
  declareRigCacheOptions(a, cache);
  if (!parseCommandLine(a, args)) return 0;
  for (const char* name : {"out", "rig"}) require(a, name);
  std::vector<EvalVariant> variants = !variantsPath.empty() ? readVariants(variantsPath) : defaultVariants();
  if (!only.empty()) {
    std::vector<std::string> fam = core::splitFields(only, ',');
    std::vector<EvalVariant> keep;
    for (auto& v : variants)
      for (auto& f : fam)
        if (v.family == f) keep.push_back(v);
    variants = keep;
  }
  std::vector<std::string> wanted;
  if (!takesList.empty()) wanted = core::splitFields(takesList, ',');
  auto want = [&](const std::string& t) {
    if (wanted.empty()) return true;
    for (auto& w : wanted)
      if (w == t) return true;
    return false;
  };

  ProgressReporter progress("eval", "runs", quiet);
  core::RigLoadOptions rigOptions;
  rigOptions.progress = [&](int done, int total) {
    return progress.update(0, 1, "loading rig " + std::to_string(done) + "/" + std::to_string(total));
  };
  const auto sharedRig = std::make_shared<const core::Rig>(core::loadRigCached(rigPath, rigOptions, cache.options()));
  const core::Rig& rig = *sharedRig;
  std::vector<EvalTake> takes;
  if (!livelink.empty()) {
    if (want("ict")) takes.push_back(ictLiveLinkTake(rig, livelink));
    if (want("ict_holdout")) takes.push_back(ictLiveLinkTake(rig, livelink, holdout));
  }
  if (!animface.empty()) {
    const std::string& dir = animface;
    if (want("jaw"))
      takes.push_back(animFaceTake(rig, "animface_jaw", "AnimFace Jaw (real optical mocap, 41 markers)",
                                   dir + "/JawMoCap.ma", map, holdout, stride));
    if (want("eyebrows"))
      takes.push_back(animFaceTake(rig, "animface_eyebrows", "AnimFace Eyebrows (real optical mocap, 41 markers)",
                                   dir + "/EyebrowsMoCap.ma", map, holdout, stride));
  }
  if (!takeName.empty() &&
      takeName.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
          std::string::npos) {
    if (!takePath.empty())
      takes.push_back(fileTake(rig, takePath, takeMap, takeTruth, takeOptions, takeName, takeTitle));
  } else {
    throw UsageError("--take-name '" + takeName + "': use letters, digits, _ and - only (it names the result files)");
  }
  if (takes.empty()) throw core::Error("blendmap eval: no takes (give --livelink, --animface or --take)");
  core::prepareOutputFolder(outDir);  // a clear error now (read-only, not a folder), not after the runs
  std::vector<EvalRun> all;
  const double totalRuns = static_cast<double>(takes.size() * variants.size());
  for (const auto& t : takes) {
    std::vector<EvalRun> runs;
    std::vector<PoseSetPanel> panels;
    int renderFrame = -1;
    const bool figures = !noFigures;
    const int first = 0, last = rig.numVertices() > 9408 ? 9408 : rig.numVertices() - 1;  // ICT-FaceKit: face area
    for (const auto& v : variants) {
      progress.update(static_cast<double>(all.size() + runs.size()), totalRuns, t.name + " " + v.name);
      EvalRun r = runEvalVariant(sharedRig, t, v, [&](const core::Retargeter& rt, const core::TakeSolution& sol) {
        if (!figures) return;
        const int frame = expressiveFrame(rt);
        renderFrame = frame;
        panels.push_back(
            {v.name, renderPoseSets(rt, sol, frame, first, last,
                                    v.name + " (frame " + std::to_string(t.take->frameNumbers[frame]) + ")")});
      });
      progress.update(static_cast<double>(all.size() + runs.size() + 1), totalRuns, t.name + " " + v.name);
      progress.clear();
      if (!quiet) {
        std::cout << t.name << "  " << v.name << ": ";
        if (!r.error.empty())
          std::cout << "failed: " << r.error << "\n";
        else
          std::cout << "dense/do-nothing " << r.metrics.denseRms / r.metrics.denseRmsDoNothing << "  held-out "
                    << r.metrics.heldoutMarkerRms << "  flips " << r.metrics.labelFlips << "  poses "
                    << r.metrics.posesPerFrame << "  active " << r.metrics.activePosesPerFrame << "  solve "
                    << r.solveMsPerFrame << " ms" << std::endl;
      }
      runs.push_back(std::move(r));
    }
    core::writeFileAtomic(outDir + "/" + t.name + ".md", "## " + t.title + "\n\n" + runsTableMarkdown(t, runs));
    if (figures) {
      std::vector<std::string> featured;
      if (!featuredList.empty()) {
        featured = core::splitFields(featuredList, ',');
      } else {
        const EvalRun *bestGlobal = nullptr, *bestLocal = nullptr;
        for (const auto& r : runs) {
          if (r.variant.name == "independent" || r.variant.name == "bp k=0.1") featured.push_back(r.variant.name);
          const double e = takeError(t, r);
          if (!std::isfinite(e)) continue;
          if (!r.labels) {
            if (!bestGlobal || e < takeError(t, *bestGlobal)) bestGlobal = &r;
          } else if (r.variant.family != "bp" && r.variant.family != "independent") {
            if (!bestLocal || e < takeError(t, *bestLocal)) bestLocal = &r;
          }
        }
        if (bestLocal) featured.push_back(bestLocal->variant.name);
        if (bestGlobal) featured.push_back(bestGlobal->variant.name);
      }
      if (!t.truth.empty() && renderFrame >= 0) {
        // The truth beside the solves, in the same camera.
        FaceView view;
        view.width = 300, view.height = 350;
        view.firstVertex = first, view.lastVertex = last;
        Image face = renderFace(rig, t.truth[renderFrame], {}, {}, view, rig.neutral);
        Image panel(face.width(), face.height() + 30);
        panel.paste(face, 0, 30);
        panel.text(4, 4, "truth (frame " + std::to_string(t.take->frameNumbers[renderFrame]) + ")", {0, 0, 0});
        panels.push_back({"truth", panel});
        featured.push_back("truth");
      }
      for (const auto& f : writeTakeFigures(t, runs, featured, panels, outDir))
        if (!quiet) std::cout << "  wrote " << outDir << "/" << f << "\n";
    }
    all.insert(all.end(), runs.begin(), runs.end());
  }
  progress.finish("finished " + std::to_string(all.size()) + " runs");
  core::writeFileAtomic(outDir + "/runs.csv", runsCsv(all));
  if (std::all_of(all.begin(), all.end(), [](const EvalRun& r) { return !r.error.empty(); }))
    throw core::Error("blendmap eval: every variant failed (the errors are in " + outDir + "/runs.csv)");
  return 0;
}

}  // namespace blendmap::app
