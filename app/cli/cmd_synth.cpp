#include <CLI/CLI.hpp>
#include <iostream>

#include "app/cli/commands.h"
#include "app/options/command_line.h"
#include "app/options/option_spec.h"
#include "core/formats/livelink.h"
#include "core/formats/pc2.h"
#include "core/formats/rig_io.h"
#include "core/formats/take_io.h"
#include "core/pipeline/retarget_outputs.h"
#include "core/synth/synth.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace blendmap::app {

int runSynth(const std::vector<std::string>& args) {
  using namespace options;
  CLI::App a(
      "Drives a rig with a Live Link Face CSV and observes it through virtual markers: writes markers.csv, map.csv,\n"
      "truth.pc2 and truth_curves.csv, a take with ground truth for `blendmap retarget --truth`.",
      "blendmap synth");
  setSynopsis(a,
              "blendmap synth --rig <rig> --curves <livelink.csv> --out <dir> [--markers N | --dense] [--noise S]\n"
              "                      [--head-motion] [--occlusion P] [--unit-scale U] [--seed K]");
  std::string rigPath, curvesPath, out, candidates;
  bool dense = false, noOffset = false, quiet = false;
  long long seed = 0;
  core::SynthOptions o;
  add(a, TextOption{"rig", "PATH", "rig folder or rig.json"}, rigPath);
  add(a, TextOption{"curves", "PATH", "Live Link Face CSV (ARKit curves)"}, curvesPath);
  add(a, TextOption{"out", "DIR", "output folder"}, out);
  add(a, IntOption{"markers", "N", 100, 3, 1000000, "number of markers, farthest-point sampled over moving vertices"},
      o.markers);
  add(a,
      TextOption{"candidates", "RANGES", "vertices markers may use, e.g. 0-9408",
                 "moving vertices of the main surface"},
      candidates);
  add(a, FlagOption{"dense", "every candidate vertex is a marker, named v<index> (a take for `retarget --dense`)"},
      dense);
  add(a, RealOption{"noise", "S", 0.0, 0.0, 1e6, "Gaussian noise per coordinate, rig units"}, o.noise);
  add(a, FlagOption{"head-motion", "add smooth rigid head motion"}, o.headMotion);
  add(a, RealOption{"occlusion", "P", 0.0, 0.0, 0.99, "probability that a sample is missing"}, o.occlusion);
  add(a,
      RealOption{"unit-scale", "U", 1.0, 1e-6, 1e6,
                 "scale of the take's units relative to the rig's (10: cm rig, mm take)"},
      o.unitScale);
  add(a, FlagOption{"no-offset", "keep the take where the rig is (default: offset it)"}, noOffset);
  add(a, IntOption{"lead-in", "N", 30, 1, 100000, "neutral frames before the performance"}, o.leadIn);
  add(a, IntOption{"seed", "K", 1, 0, 1LL << 62, "random seed"}, seed);
  add(a, RealOption{"fps", "F", 60.0, 1.0, 10000.0, "frame rate of the resampled curves and the take"}, o.fps);
  add(a, FlagOption{"quiet", "print nothing but errors"}, quiet);
  if (!parseCommandLine(a, args)) return 0;
  for (const char* name : {"rig", "curves", "out"}) require(a, name);
  o.offset = !noOffset;
  o.seed = static_cast<uint64_t>(seed);
  core::OutputStaging stage(out);  // checks the output folder before the slow part

  core::Rig rig = core::loadRig(rigPath);
  if (!candidates.empty()) o.candidates = core::parseVertexRanges(candidates, rig.numVertices());
  if (dense) {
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
  if (!quiet) {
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
