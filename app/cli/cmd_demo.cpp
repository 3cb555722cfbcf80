#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/cli/commands.h"
#include "app/cli/solve_options.h"
#include "app/options/command_line.h"
#include "core/demo/demo_scene.h"
#include "core/formats/pc2.h"
#include "core/formats/rig_io.h"
#include "core/formats/take_io.h"
#include "core/pipeline/pipeline.h"
#include "core/pipeline/retarget_outputs.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/format.h"

namespace blendmap::app {

namespace {
std::string cell(double v, const char* f = "%.4f") {
  return core::fmt(f, v);
}
}  // namespace

int runDemo(const std::vector<std::string>& args) {
  using namespace options;
  CLI::App a(
      "Runs the whole pipeline on the embedded default: a demo rig and a 10.5 s marker take made by our own code\n"
      "(48 markers in millimetres, head motion, noise, occlusion, ground truth). Solves it with BP and with the\n"
      "independent baseline, writes both results and prints how they compare.",
      "blendmap demo");
  setSynopsis(a, "blendmap demo [--out <dir>]");
  std::string out = "blendmap-demo";
  bool quiet = false;
  add(a, TextOption{"out", "DIR", "output folder", "blendmap-demo"}, out);
  add(a, FlagOption{"quiet", "print only where the outputs are"}, quiet);
  SolveOptionValues solve;
  declareSolveOptions(a, solve);
  if (!parseCommandLine(a, args)) return 0;
  core::RetargetJob job;
  readSolveOptions(a, solve, job);
  namespace fs = std::filesystem;
  {
    std::error_code ec;
    if (fs::exists(out, ec) && !fs::is_directory(out, ec))
      throw core::Error(out + ": exists and is not a folder; choose another --out");
    fs::create_directories(out, ec);
    if (ec) throw core::Error(out + ": cannot create the output folder: " + ec.message());
  }

  if (!quiet) std::cout << "blendmap demo: generating the demo rig and take...\n";
  core::DemoScene scene = core::makeDemoScene();
  core::saveRig(scene.rig, (fs::path(out) / "rig").string());
  {
    core::OutputStaging stage((fs::path(out) / "take").string());
    stage.write("markers.csv", core::takeCsvText(scene.take));
    stage.write("map.csv", core::markerMapCsvText(scene.map));
    stage.write("truth_curves.csv",
                core::curvesCsvText(scene.rig.poseNames, scene.take.frameNumbers, scene.truthCurves));
    stage.write("truth.pc2", [&](std::ostream& os) {
      core::Pc2Header h;
      h.points = scene.rig.numVertices();
      h.samples = static_cast<int>(scene.truth.size());
      core::Pc2Writer w(os, h);
      for (const auto& m : scene.truth) w.write(m);
    });
    stage.commit();
  }
  scene.take.source = (fs::path(out) / "take" / "markers.csv").string();

  core::RetargetSetup setup = job.setup;
  for (int m : core::holdoutMarkers(scene.take.numMarkers(), job.holdout)) setup.excludedMarkers.push_back(m);
  // The rig and take move into the Retargeter (shared, read-only from here on).
  core::Retargeter retargeter(std::make_shared<const core::Rig>(std::move(scene.rig)),
                              std::make_shared<const core::Take>(std::move(scene.take)), scene.markerVertices, setup);
  const core::Rig& rig = retargeter.rig();
  const core::Take& take = retargeter.take();
  retargeter.precompute();
  const double unaryMs = retargeter.unaryMsTotal();

  struct Row {
    std::string name;
    core::TakeMetrics m;
    double solveMs;
  };
  std::vector<Row> rows;
  for (core::SolverKind kind : {core::SolverKind::Independent, core::SolverKind::Bp}) {
    core::SolveParams params = job.params;
    params.solver = kind;
    core::TakeSolution solution = retargeter.solve(params);
    core::ReportTimings t;
    t.unaryMs = unaryMs;
    t.solveMs = solution.solveMs;
    const std::string dir = (fs::path(out) / core::solverName(kind)).string();
    core::Evaluation ev = core::writeRetargetOutputs(retargeter, solution, &scene.truth, dir, t);
    rows.push_back({core::solverName(kind), ev.metrics, solution.solveMs / retargeter.numFrames()});
  }

  if (!quiet) {
    std::cout << "  rig   " << rig.numVertices() << " vertices, " << rig.numPoses() << " poses, "
              << retargeter.labels().size() << " pose sets\n";
    std::cout << "  take  " << take.numFrames() << " frames at 60 fps, " << take.numMarkers()
              << " markers (mm, head motion, 0.2 mm noise, 1% occlusion)\n";
    std::cout << "  k_s = " << job.params.ks << ", k_t = " << job.params.kt << "\n\n";
    std::cout << "  solver        flips   edge disc.  poses/frame  dense RMS/do-nothing  jitter  ms/frame\n";
    for (const auto& r : rows)
      std::cout << "  " << r.name << std::string(14 - r.name.size(), ' ') << cell(r.m.labelFlips) << "  "
                << cell(r.m.edgeDiscontinuity) << "      " << cell(r.m.posesPerFrame, "%6.2f") << "       "
                << cell(r.m.denseRms / r.m.denseRmsDoNothing) << "              " << cell(r.m.jitterRatio, "%.2f")
                << "    " << cell(r.solveMs, "%.2f") << "\n";
    std::cout << "\n";
  }
  std::cout << "outputs in " << fs::absolute(out).string() << ":\n"
            << "  rig/              the demo rig as OBJs + rig.json\n"
            << "  take/             markers.csv, map.csv, truth.pc2, truth_curves.csv\n"
            << "  bp/, independent/ labels.csv, curves.csv, mesh.pc2, report.json\n";
  return 0;
}

}  // namespace blendmap::app
