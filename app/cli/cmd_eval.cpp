#include <filesystem>
#include <iostream>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/eval/eval_report.h"
#include "app/eval/eval_takes.h"
#include "app/eval/eval_variants.h"
#include "core/rig/rig_io.h"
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
      .option("takes", "LIST", "comma-separated subset of ict,ict_holdout,jaw,eyebrows", "all that are given")
      .option("variants", "PATH", "variants file (family ; name ; sweep ; options per line)", "the built-in list")
      .option("only", "LIST", "comma-separated families to run (e.g. bp,global)", "all")
      .option("stride", "N", "AnimFace: keep every N-th frame", "1")
      .option("holdout", "K", "AnimFace (and ict_holdout): hide every K-th marker", "5")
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
  if (takes.empty()) throw core::Error("blendmap eval: no takes (give --livelink and/or --animface)");
  std::filesystem::create_directories(outDir);
  std::vector<EvalRun> all;
  for (const auto& t : takes) {
    std::vector<EvalRun> runs;
    for (const auto& v : variants) {
      EvalRun r = runEvalVariant(rig, t, v);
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
    all.insert(all.end(), runs.begin(), runs.end());
  }
  core::writeFileAtomic(outDir + "/runs.csv", runsCsv(all));
  return 0;
}

}  // namespace blendmap::app
