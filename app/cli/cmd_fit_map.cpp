#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/cli/commands.h"
#include "app/eval/face_render.h"
#include "app/options/command_line.h"
#include "app/options/option_spec.h"
#include "core/align/map_fit.h"
#include "core/formats/marker_map_edit.h"
#include "core/formats/rig_io.h"
#include "core/formats/take_io.h"
#include "core/synth/synth.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace blendmap::app {

int runFitMap(const std::vector<std::string>& args) {
  using namespace options;
  CLI::App a(
      "Makes a marker map for a take whose markers were never on the rig: a similarity transform fitted on a few\n"
      "named landmark markers (marker,vertex or marker,landmark rows) takes the chosen frame onto the rig neutral,\n"
      "and every marker snaps to the nearest candidate vertex. Writes marker,vertex CSV and optionally an overlay.",
      "blendmap fit-map");
  setSynopsis(
      a,
      "blendmap fit-map --rig <rig> --take <take> --landmarks <landmarks.csv> [--landmark-json <vertex_indices.json>]\n"
      "                        [--candidates 0-6705] [--frame N] [--refine N] --out <map.csv> [--overlay <png>]");
  std::string rigPath, takePath, landmarks, landmarkJson, candidates, out, overlay;
  bool quiet = false;
  core::MapFitOptions o;
  add(a, TextOption{"rig", "PATH", "rig folder or rig.json"}, rigPath);
  add(a, TextOption{"take", "PATH", "marker take (CSV, TRC, Maya ASCII .ma, C3D)"}, takePath);
  add(a, TextOption{"landmarks", "PATH", "CSV marker,vertex or marker,landmark (landmark: index into --landmark-json)"},
      landmarks);
  add(a, TextOption{"landmark-json", "PATH", "ICT-FaceKit vertex_indices.json (its idx_to_landmark_verts)"},
      landmarkJson);
  add(a, TextOption{"candidates", "RANGES", "vertices markers may snap to, e.g. 0-6705", "every vertex"}, candidates);
  add(a,
      IntOption{"frame", "N", -1, -1, 1000000000, "frame number of the take used (a neutral expression; -1: the first)",
                "first frame"},
      o.frame);
  add(a, IntOption{"refine", "N", 0, 0, 100, "rounds of refitting the similarity on all snapped markers"},
      o.refineIterations);
  add(a, FlagOption{"keep-landmark-vertices", "landmark markers take their listed vertex instead of snapping"},
      o.keepLandmarkVertices);
  add(a, TextOption{"out", "PATH", "output marker map CSV"}, out);
  add(a,
      TextOption{"overlay", "PATH", "PNG: the rig neutral with the aligned markers (dots) and their vertices (rings)"},
      overlay);
  add(a, FlagOption{"quiet", "print nothing but errors"}, quiet);
  if (!parseCommandLine(a, args)) return 0;
  for (const char* name : {"rig", "take", "landmarks", "out"}) require(a, name);
  const core::Rig rig = core::loadRig(rigPath);
  const core::Take take = core::loadTake(takePath);
  std::vector<int> landmarkVertices;
  if (!landmarkJson.empty()) landmarkVertices = core::readIctLandmarkVertices(landmarkJson, rig.numVertices());
  o.landmarks = core::readMapLandmarks(landmarks, landmarkVertices, rig.numVertices());
  if (!candidates.empty()) o.candidates = core::parseVertexRanges(candidates, rig.numVertices());
  if (!overlay.empty() && core::samePath(overlay, out))
    throw core::Error("--overlay and --out name the same file (" + out + "); give the overlay PNG another name");
  const core::MapFitResult r = core::fitMarkerMap(take, rig, o);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "made by blendmap fit-map: %zu landmarks, scale %.6g, landmark RMS %.4g rig units, refine %d",
                o.landmarks.size(), r.scale, r.landmarkRms, o.refineIterations);
  core::saveMarkerMap(r.map, out, buf);
  if (!overlay.empty()) {
    FaceView view;
    view.width = 620, view.height = 720;
    view.lastVertex =
        o.candidates.empty() ? rig.numVertices() - 1 : *std::max_element(o.candidates.begin(), o.candidates.end());
    std::vector<MarkerDot> dots;
    for (size_t m = 0; m < r.aligned.size(); ++m) {
      dots.push_back({rig.neutral.row(r.map.vertices[m]).transpose(), {20, 60, 220}, 4.0, true, ""});
      dots.push_back({r.aligned[m], {230, 30, 30}, 2.2, false, r.map.markers[m]});
    }
    for (const auto& l : o.landmarks)
      dots.push_back({rig.neutral.row(l.vertex).transpose(), {20, 170, 40}, 2.0, false, ""});
    Image front = renderFace(rig, rig.neutral, {}, dots, view, rig.neutral);
    view.yawDegrees = 60;
    for (auto& d : dots) d.label.clear();
    Image side = renderFace(rig, rig.neutral, {}, dots, view, rig.neutral);
    Image both(front.width() * 2, front.height() + 24);
    both.paste(front, 0, 24);
    both.paste(side, front.width(), 24);
    both.text(6, 6, "red: aligned markers  blue rings: snapped vertices  green: landmark vertices", {0, 0, 0});
    both.writePng(overlay);
  }
  if (!quiet) {
    std::printf("blendmap fit-map: %d markers, %zu landmarks, scale %.5g, landmark RMS %.4g rig units\n",
                take.numMarkers(), o.landmarks.size(), r.scale, r.landmarkRms);
    double worst = 0;
    for (size_t m = 0; m < r.snapDistance.size(); ++m) {
      std::printf("  %-18s -> vertex %5d  (snap %.3f)\n", r.map.markers[m].c_str(), r.map.vertices[m],
                  r.snapDistance[m]);
      worst = std::max(worst, r.snapDistance[m]);
    }
    std::printf("  largest snap distance %.3f rig units; wrote %s\n", worst, out.c_str());
  }
  return 0;
}

}  // namespace blendmap::app
