#include <iostream>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "core/formats/livelink.h"
#include "core/formats/pc2.h"
#include "core/formats/rig_io.h"
#include "core/formats/take_io.h"
#include "core/pipeline/retarget_outputs.h"
#include "core/synth/synth.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace blendmap::app {

int runSynth(int argc, char** argv) {
  Args a(
      "synth",
      "blendmap synth --rig <rig> --curves <livelink.csv> --out <dir> [--markers N | --dense] [--noise S]\n"
      "                      [--head-motion] [--occlusion P] [--unit-scale U] [--seed K]",
      "Drives a rig with a Live Link Face CSV and observes it through virtual markers: writes markers.csv, map.csv,\n"
      "truth.pc2 and truth_curves.csv, a take with ground truth for `blendmap retarget --truth`.");
  a.option("rig", "PATH", "rig folder or rig.json")
      .option("curves", "PATH", "Live Link Face CSV (ARKit curves)")
      .option("out", "DIR", "output folder")
      .option("markers", "N", "number of markers, farthest-point sampled over moving vertices", "100")
      .option("candidates", "RANGES", "vertices markers may use, e.g. 0-9408", "moving vertices of the main surface")
      .option("dense", "", "every candidate vertex is a marker, named v<index> (a take for `retarget --dense`)")
      .option("noise", "S", "Gaussian noise per coordinate, rig units", "0")
      .option("head-motion", "", "add smooth rigid head motion")
      .option("occlusion", "P", "probability that a sample is missing", "0")
      .option("unit-scale", "U", "scale of the take's units relative to the rig's (10: cm rig, mm take)", "1")
      .option("no-offset", "", "keep the take where the rig is (default: offset it)")
      .option("lead-in", "N", "neutral frames before the performance", "30")
      .option("seed", "K", "random seed", "1")
      .option("fps", "F", "frame rate of the resampled curves and the take", "60")
      .option("quiet", "", "print nothing but errors");
  if (!a.parse(argc, argv, 2)) {
    std::cout << a.help();
    return 0;
  }
  const std::string rigPath = a.required("rig"), curvesPath = a.required("curves"), out = a.required("out");
  core::SynthOptions o;
  o.markers = static_cast<int>(a.integer("markers", 100, 3, 1000000));
  o.noise = a.number("noise", 0.0, 0.0, 1e6);
  o.headMotion = a.has("head-motion");
  o.occlusion = a.number("occlusion", 0.0, 0.0, 0.99);
  o.unitScale = a.number("unit-scale", 1.0, 1e-6, 1e6);
  o.offset = !a.has("no-offset");
  o.leadIn = static_cast<int>(a.integer("lead-in", 30, 1, 100000));
  o.seed = static_cast<uint64_t>(a.integer("seed", 1, 0, 1L << 62));
  o.fps = a.number("fps", 60.0, 1.0, 10000.0);
  core::OutputStaging stage(out);  // checks the output folder before the slow part

  core::Rig rig = core::loadRig(rigPath);
  if (a.has("candidates")) o.candidates = core::parseVertexRanges(a.str("candidates"), rig.numVertices());
  if (a.has("dense")) {
    o.markerVertices = o.candidates.empty() ? core::defaultMarkerCandidates(rig) : o.candidates;
    o.nameByVertex = true;
  }
  core::LiveLinkTake ll = core::readLiveLinkCsv(curvesPath, o.fps);
  core::CurveBinding binding = core::bindLiveLink(ll, rig);
  if (binding.unmatched.size() == ll.channels.size())
    throw core::Error(curvesPath + ": none of its channels matches a pose of the rig " + rigPath +
                      " (ARKit names map to the rig as EyeBlinkLeft -> eyeBlink_L)");
  core::SynthResult r = core::synthesize(rig, binding.weights, o);

  stage.write("markers.csv", core::takeCsvText(r.take));
  stage.write("map.csv", core::markerMapCsvText(r.map));
  stage.write("truth_curves.csv", core::curvesCsvText(rig.poseNames, r.take.frameNumbers, r.curves));
  stage.write("truth.pc2", [&](std::ostream& os) {
    core::Pc2Header h;
    h.points = rig.numVertices();
    h.samples = static_cast<int>(r.truth.size());
    core::Pc2Writer w(os, h);
    for (const auto& m : r.truth) w.write(m);
  });
  stage.commit();
  if (!a.has("quiet")) {
    std::cout << "blendmap synth: " << r.take.numFrames() << " frames (" << o.leadIn << " neutral lead-in + "
              << ll.values.rows() << " from " << curvesPath << ", " << ll.droppedFrames
              << " dropped frames interpolated), " << r.take.numMarkers() << " markers\n";
    std::cout << "  noise " << o.noise << " rig units, occlusion " << o.occlusion << ", unit scale " << o.unitScale
              << (o.headMotion ? ", head motion" : "") << ", seed " << o.seed << "\n";
    std::cout << "  unmatched channels (" << binding.unmatched.size() << "):";
    for (const auto& u : binding.unmatched) std::cout << ' ' << u;
    std::cout << "\n  poses no channel drives (" << binding.undriven.size() << "):";
    for (const auto& u : binding.undriven) std::cout << ' ' << u;
    std::cout << "\n  wrote " << out << "/{markers.csv, map.csv, truth.pc2, truth_curves.csv}\n";
  }
  return 0;
}

}  // namespace blendmap::app
