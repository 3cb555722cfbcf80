// blendmap map convert: a marker map carried from one export of a face to another by position (issue 12). A vertex
// index means nothing on another export (a glTF export splits and welds vertices, another tool reorders them); the
// point on the neutral does.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>

#include "app/cli/commands.h"
#include "app/options/command_line.h"
#include "app/options/option_spec.h"
#include "core/formats/marker_map.h"
#include "core/formats/rig_io.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/format.h"

namespace blendmap::app {

int runMap(const std::vector<std::string>& args) {
  using namespace options;
  if (args.empty() || (args[0] != "convert" && args[0] != "--help" && args[0] != "-h"))
    throw UsageError("blendmap map: expected the subcommand `convert` (blendmap map convert --help)");
  CLI::App a(
      "Carries a marker map from one rig to another export of the same face: each marker's vertex on --from-rig\n"
      "(or its point, for a map by position) snaps to the nearest vertex of --to-rig's neutral. Writes\n"
      "marker,vertex (or marker,x,y,z with --positions) atomically and reports how far each marker moved.",
      "blendmap map convert");
  setSynopsis(a, "blendmap map convert --from-rig <rig A> --to-rig <rig B> --map <map.csv> --out <map2.csv>");
  std::string fromRig, toRig, mapPath, out;
  bool positions = false, quiet = false;
  add(a, TextOption{"from-rig", "PATH", "the rig the map was made for (folder, rig.json or .glb)"}, fromRig);
  add(a, TextOption{"to-rig", "PATH", "the rig to carry it to"}, toRig);
  add(a, TextOption{"map", "PATH", "marker map CSV: marker,vertex or marker,x,y,z"}, mapPath);
  add(a, TextOption{"out", "PATH", "the converted map"}, out);
  add(a, FlagOption{"positions", "write marker,x,y,z (points on --to-rig's neutral) instead of vertex indices"},
      positions);
  add(a, FlagOption{"quiet", "print nothing but errors"}, quiet);
  const std::vector<std::string> rest(args.begin() + (args[0] == "convert" ? 1 : 0), args.end());
  if (!parseCommandLine(a, rest)) return 0;
  for (const char* name : {"from-rig", "to-rig", "map", "out"}) require(a, name);
  const core::Rig from = core::loadRig(fromRig);
  const core::MarkerMap map = core::readMarkerMap(mapPath, from.numVertices(), &from.neutral);
  const core::Rig to = core::loadRig(toRig);
  std::string text = positions ? "marker,x,y,z\n" : "marker,vertex\n";
  double worst = 0.0;
  std::string worstMarker;
  for (size_t i = 0; i < map.markers.size(); ++i) {
    const Eigen::RowVector3d p = from.neutral.row(map.vertices[i]);
    const auto [v, d] = core::nearestVertex(to.neutral, p);
    if (d >= worst) worst = d, worstMarker = map.markers[i];
    if (positions) {
      const Eigen::RowVector3d q = to.neutral.row(v);
      text += map.markers[i] + "," + core::fmt("%.9g", q[0]) + "," + core::fmt("%.9g", q[1]) + "," +
              core::fmt("%.9g", q[2]) + "\n";
    } else {
      text += map.markers[i] + "," + std::to_string(v) + "\n";
    }
  }
  // A face in other units or placed elsewhere is not "the same face": refuse rather than snap everything to a corner.
  const double tolerance = 0.01 * to.diagonal();
  if (worst > tolerance)
    throw core::Error("blendmap map convert: marker '" + worstMarker + "' lands " + core::fmt("%.4g", worst) +
                      " rig units from the nearest vertex of " + toRig + " (over 1% of its size, " +
                      core::fmt("%.4g", tolerance) +
                      "): the rigs are not the same face in the same units and place; nothing was written");
  core::writeFileAtomic(out, text);
  if (!quiet)
    std::printf("blendmap map convert: wrote %s (%zu markers; the largest move %.4g rig units, %s)\n", out.c_str(),
                map.markers.size(), worst, worstMarker.c_str());
  return 0;
}

}  // namespace blendmap::app
