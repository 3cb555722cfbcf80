// blendmap-studio: the interactive viewer and editor. See `blendmap-studio --help`.

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>

#include "app/studio/studio_window.h"
#include "core/util/error.h"
#include "ui/studio_ui.h"

namespace {

const char* kUsage =
    "blendmap-studio: look at, tune and export facial retargets (optimized local blendshape mapping).\n\n"
    "usage: blendmap-studio [--rig PATH --take PATH [--map PATH] [--truth PATH]] [--session FILE] [options]\n"
    "       blendmap-studio --screenshot out.png [--frame N] [--view bp|independent|compare]\n"
    "                       [--coloring poseset|weight:<pose>|error|flips|plain] [--size WxH] [...]\n\n"
    "With no files it opens the embedded default (the demo rig and take that `blendmap demo` uses).\n\n"
    "files:\n"
    "  --rig PATH          rig folder of OBJs or rig.json\n"
    "  --take PATH         marker take (CSV, TRC, C3D, Maya ASCII)\n"
    "  --map PATH          marker map CSV (default: markers named v<index>)\n"
    "  --truth PATH        truth PC2 of the take (dense error, colouring by error against it)\n"
    "  --fps F             frame rate when the take does not say (default 60)\n"
    "  --displacement rig|take  targets relative to the rig neutral (default) or to the take's neutral frame\n"
    "                      (real actors, e.g. AnimFace), as in blendmap retarget\n"
    "  --stable M1,M2,...  markers that remove head motion (default: those the poses move least)\n"
    "  --neutral-frame N   take frame number of the neutral frame (default: the first)\n"
    "  --session FILE      open a saved session (JSON)\n"
    "solver:\n"
    "  --solver bp|independent   --ks K   --kt K   --max-sweeps N   --damping D\n"
    "view:\n"
    "  --frame N           start at frame index N (0-based)\n"
    "  --view MODE         bp, independent or compare\n"
    "  --coloring C        poseset, weight:<pose>, error, flips or plain\n"
    "  --size WxH          window size in pixels (default 1600x900)\n"
    "  --unlit             draw colours without shading\n"
    "  --wireframe         draw polygon edges\n"
    "  --hide LAYERS       comma list of layers to hide: targets, reconstructed, errors, markers (all three), face,\n"
    "                      metrics\n"
    "marker map:\n"
    "  --map-mode          start in the marker map mode (M), marker names shown\n"
    "  --select-marker M   select marker M in the map mode\n"
    "  --remap M:V         re-map marker M to rig vertex V once the take is open, as a click would (repeatable)\n"
    "headless:\n"
    "  --screenshot PNG    render the real window once the frame is solved, write PNG (+ PNG.json describing the\n"
    "                      viewports, their markers on screen and their legends) and exit\n"
    "  --measure           measure playback frame rate, slider-to-viewport latency and whole-take re-solve time;\n"
    "                      print JSON and exit\n"
    "  --measure-out FILE  also write that JSON here\n"
    "  --timeout S         give up headless runs after S seconds (default 600)\n"
    "  --hover X,Y         headless: hover pixel (X, Y) of the first viewport, so the screenshot shows the inspector\n"
    "  --show WINDOW       headless: open the help or the file browser before the screenshot (help, browser)\n"
    "  --config-dir DIR    where recent files and the autosave go\n\n"
    "exit codes: 0 ok, 1 a file could not be loaded, 2 bad arguments, 3 no display / no OpenGL 3.3, 4 rendering or\n"
    "writing the screenshot failed.\n\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double number(const std::string& opt, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !(x >= lo && x <= hi))
    throw UsageError("--" + opt + " expects a number between " + std::to_string(lo) + " and " + std::to_string(hi) +
                     " (got '" + v + "')");
  return x;
}

int run(int argc, char** argv) {
  using namespace blendmap;
  studio::StudioOptions o;
  studio::WindowOptions w;
  o.source.demo = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage << "keyboard and mouse:\n" << ui::keyboardHelp() << "\n";
      return 0;
    }
    if (a == "--version") {
      std::cout << "blendmap-studio 0.1.0\n";
      return 0;
    }
    if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + a + "'");
    const std::string opt = a.substr(2);
    auto flag = [&](const char* name) { return opt == name; };
    if (flag("unlit")) {
      o.view.layers.lit = false;
      continue;
    }
    if (flag("wireframe")) {
      o.view.layers.wireframe = true;
      continue;
    }
    if (flag("measure")) {
      w.measure = true;
      continue;
    }
    if (flag("map-mode")) {
      o.view.mapEdit.active = true;
      continue;
    }
    if (i + 1 >= argc) throw UsageError("--" + opt + " needs a value (see --help)");
    const std::string v = argv[++i];
    if (opt == "rig")
      o.source.rig = v, o.source.demo = false;
    else if (opt == "take")
      o.source.take = v, o.source.demo = false;
    else if (opt == "map")
      o.source.map = v;
    else if (opt == "truth")
      o.source.truth = v;
    else if (opt == "fps")
      o.source.fps = number(opt, v, 1e-3, 1e5);
    else if (opt == "displacement") {
      if (v != "rig" && v != "take") throw UsageError("--displacement expects rig or take (got '" + v + "')");
      o.source.takeDisplacement = v == "take";
    } else if (opt == "stable") {
      std::stringstream ss(v);
      std::string m;
      while (std::getline(ss, m, ','))
        if (!m.empty()) o.source.stableMarkers.push_back(m);
    } else if (opt == "neutral-frame")
      o.source.neutralFrame = static_cast<int>(number(opt, v, 0, 1e9));
    else if (opt == "select-marker") {
      o.startupMarker = v;
      o.view.mapEdit.active = true;
    } else if (opt == "remap") {
      const size_t c = v.rfind(':');
      if (c == std::string::npos || c == 0) throw UsageError("--remap expects MARKER:VERTEX (got '" + v + "')");
      o.startupRemaps.emplace_back(v.substr(0, c), static_cast<int>(number("remap", v.substr(c + 1), 0, 1e9)));
    } else if (opt == "hover") {
      const size_t c = v.find(',');
      if (c == std::string::npos) throw UsageError("--hover expects X,Y pixels (got '" + v + "')");
      w.hoverX = static_cast<float>(number("hover", v.substr(0, c), 0, 1e5));
      w.hoverY = static_cast<float>(number("hover", v.substr(c + 1), 0, 1e5));
    } else if (opt == "show") {
      if (v != "help" && v != "browser") throw UsageError("--show expects help or browser (got '" + v + "')");
      w.showWindow = v;
    } else if (opt == "session")
      o.sessionPath = v;
    else if (opt == "solver")
      o.params.solver = core::parseSolverKind(v);
    else if (opt == "ks")
      o.params.ks = number(opt, v, 0, 1e6);
    else if (opt == "kt")
      o.params.kt = number(opt, v, 0, 1e6);
    else if (opt == "max-sweeps")
      o.params.bp.maxSweeps = static_cast<int>(number(opt, v, 1, 10000));
    else if (opt == "damping")
      o.params.bp.damping = number(opt, v, 0, 0.99);
    else if (opt == "frame")
      o.frame = static_cast<int>(number(opt, v, 0, 1e9));
    else if (opt == "view") {
      if (!ui::parseViewMode(v, o.view.mode))
        throw UsageError("--view expects bp, independent or compare (got '" + v + "')");
    } else if (opt == "coloring" || opt == "colouring") {
      std::string err;
      if (!ui::parseColoring(v, o.view.coloring, &err)) throw UsageError("--coloring: " + err);
    } else if (opt == "size") {
      const size_t x = v.find('x');
      if (x == std::string::npos) throw UsageError("--size expects WxH, e.g. 1600x900 (got '" + v + "')");
      w.width = static_cast<int>(number("size", v.substr(0, x), 320, 8192));
      w.height = static_cast<int>(number("size", v.substr(x + 1), 240, 8192));
    } else if (opt == "hide") {
      std::stringstream ss(v);
      std::string layer;
      while (std::getline(ss, layer, ',')) {
        if (layer == "targets")
          o.view.layers.targets = false;
        else if (layer == "reconstructed")
          o.view.layers.reconstructed = false;
        else if (layer == "errors")
          o.view.layers.errors = false;
        else if (layer == "markers")
          o.view.layers.targets = o.view.layers.reconstructed = o.view.layers.errors = false;
        else if (layer == "face")
          o.view.layers.mesh = false;
        else if (layer == "metrics")
          o.view.showMetrics = false;
        else
          throw UsageError("--hide: unknown layer '" + layer +
                           "' (targets, reconstructed, errors, markers, face, metrics)");
      }
    } else if (opt == "screenshot")
      w.screenshot = v;
    else if (opt == "measure-out")
      w.measureOut = v;
    else if (opt == "timeout")
      w.timeoutSeconds = number(opt, v, 1, 1e6);
    else if (opt == "config-dir")
      o.configDir = v;
    else
      throw UsageError("unknown option --" + opt + " (see --help)");
  }
  if (!o.source.demo && (o.source.rig.empty() || o.source.take.empty()))
    throw UsageError("--rig and --take go together (or give neither for the embedded default)");
  if (!o.source.demo && !o.sessionPath.empty()) throw UsageError("give either --session or --rig/--take, not both");
  return studio::runStudioWindow(std::move(o), w);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "blendmap-studio: " << e.what() << "\n";
    return blendmap::studio::kExitUsage;
  } catch (const blendmap::core::Error& e) {
    std::cerr << "blendmap-studio: " << e.what() << "\n";
    return blendmap::studio::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "blendmap-studio: internal error: " << e.what() << "\n";
    return 5;
  }
}
