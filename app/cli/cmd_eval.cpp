#include <cmath>
#include <filesystem>
#include <iostream>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/eval/eval_figures.h"
#include "app/eval/eval_report.h"
#include "app/eval/eval_takes.h"
#include "app/eval/eval_variants.h"
#include "app/eval/face_render.h"
#include "core/formats/rig_io.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::app {

int runEval(int argc, char** argv) {
  Args a("eval",
         "blendmap eval --rig <ict-facekit> [--livelink <take.csv>] [--animface <dir> --map <map.csv>] --out <dir>",
         "Runs takes x solvers x a parameter sweep in process and writes results/*.md tables, a runs CSV and PNG\n"
         "plots (see results/README.md for the commands that regenerate the committed results).");
  a.option("rig", "PATH", "rig folder (ICT-FaceKit)")
      .option("livelink", "PATH", "Live Link Face CSV: adds the ICT-FaceKit + Live Link take (ground truth)")
      .option("animface", "DIR", "folder with JawMoCap.ma and EyebrowsMoCap.ma: adds the AnimFace takes")
      .option("map", "PATH", "marker map of the AnimFace markers on the rig", "assets/maps/animface_ict.csv")
      .option("take", "PATH", "any other take file (markers v<index> or --take-map), named 'take' in the results")
      .option("take-map", "PATH", "marker map for --take")
      .option("take-truth", "PATH", "truth PC2 for --take (dense RMS)")
      .option("take-options", "OPTIONS", "retarget options every variant gets on --take (e.g. \"--holdout 4\")")
      .option("takes", "LIST", "comma-separated subset of ict,ict_holdout,jaw,eyebrows", "all that are given")
      .option("variants", "PATH", "variants file (family ; name ; sweep ; options per line)", "the built-in list")
      .option("only", "LIST", "comma-separated families to run (e.g. bp,global)", "all")
      .option("stride", "N", "AnimFace: keep every N-th frame", "1")
      .option("holdout", "K", "AnimFace (and ict_holdout): hide every K-th marker", "5")
      .option("featured", "LIST", "variants (names) shown over time and side by side",
              "independent, bp k=0.1, the best global and the best other local variant")
      .option("no-figures", "", "write the tables only")
      .option("out", "DIR", "output folder for the tables, CSV and plots")
      .option("quiet", "", "print nothing but errors");
  if (!a.parse(argc, argv, 2)) {
    std::cout << a.help();
    return 0;
  }
  const std::string outDir = a.required("out");
  const bool quiet = a.has("quiet");
  const int holdout = static_cast<int>(a.integer("holdout", 5, 2, 1000));
  const int stride = static_cast<int>(a.integer("stride", 1, 1, 1000));
  std::vector<EvalVariant> variants = a.has("variants") ? readVariants(a.str("variants")) : defaultVariants();
  if (a.has("only")) {
    std::vector<std::string> fam = core::splitFields(a.str("only"), ',');
    std::vector<EvalVariant> keep;
    for (auto& v : variants)
      for (auto& f : fam)
        if (v.family == f) keep.push_back(v);
    variants = keep;
  }
  std::vector<std::string> wanted;
  if (a.has("takes")) wanted = core::splitFields(a.str("takes"), ',');
  auto want = [&](const std::string& t) {
    if (wanted.empty()) return true;
    for (auto& w : wanted)
      if (w == t) return true;
    return false;
  };

  const core::Rig rig = core::loadRig(a.required("rig"));
  std::vector<EvalTake> takes;
  if (a.has("livelink")) {
    if (want("ict")) takes.push_back(ictLiveLinkTake(rig, a.str("livelink")));
    if (want("ict_holdout")) takes.push_back(ictLiveLinkTake(rig, a.str("livelink"), holdout));
  }
  if (a.has("animface")) {
    const std::string dir = a.str("animface"), map = a.str("map", "assets/maps/animface_ict.csv");
    if (want("jaw"))
      takes.push_back(animFaceTake(rig, "animface_jaw", "AnimFace Jaw (real optical mocap, 41 markers)",
                                   dir + "/JawMoCap.ma", map, "", holdout, stride));
    if (want("eyebrows"))
      takes.push_back(animFaceTake(rig, "animface_eyebrows", "AnimFace Eyebrows (real optical mocap, 41 markers)",
                                   dir + "/EyebrowsMoCap.ma", map, "NoseTop,NoseHead,NoseHead_L,NoseHead_R", holdout,
                                   stride));
  }
  if (a.has("take"))
    takes.push_back(fileTake(rig, a.str("take"), a.str("take-map"), a.str("take-truth"), a.str("take-options")));
  if (takes.empty()) throw core::Error("blendmap eval: no takes (give --livelink, --animface or --take)");
  std::filesystem::create_directories(outDir);
  std::vector<EvalRun> all;
  for (const auto& t : takes) {
    std::vector<EvalRun> runs;
    std::vector<PoseSetPanel> panels;
    int renderFrame = -1;
    const bool figures = !a.has("no-figures");
    const int first = 0, last = rig.numVertices() > 9408 ? 9408 : rig.numVertices() - 1;  // ICT-FaceKit: face area
    for (const auto& v : variants) {
      EvalRun r = runEvalVariant(rig, t, v, [&](const core::Retargeter& rt, const core::TakeSolution& sol) {
        if (!figures) return;
        const int frame = expressiveFrame(rt);
        renderFrame = frame;
        panels.push_back(
            {v.name, renderPoseSets(rt, sol, frame, first, last,
                                    v.name + " (frame " + std::to_string(t.take.frameNumbers[frame]) + ")")});
      });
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
      if (a.has("featured")) {
        featured = core::splitFields(a.str("featured"), ',');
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
        panel.text(4, 4, "truth (frame " + std::to_string(t.take.frameNumbers[renderFrame]) + ")", {0, 0, 0});
        panels.push_back({"truth", panel});
        featured.push_back("truth");
      }
      for (const auto& f : writeTakeFigures(t, runs, featured, panels, outDir))
        if (!quiet) std::cout << "  wrote " << outDir << "/" << f << "\n";
    }
    all.insert(all.end(), runs.begin(), runs.end());
  }
  core::writeFileAtomic(outDir + "/runs.csv", runsCsv(all));
  return 0;
}

}  // namespace blendmap::app
