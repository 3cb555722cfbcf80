// blendmap-studio: the interactive viewer and editor. See `blendmap-studio --help`.
//
// The options it shares with `blendmap retarget` (solver, k_s, k_t, sweeps, damping, displacement, stable markers,
// neutral frame, fps) are declared once in app/options/solve_options.h; only the studio's own are declared here.

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <string>

#include "app/options/command_line.h"
#include "app/options/option_spec.h"
#include "app/options/solve_options.h"
#include "app/studio/studio_window.h"
#include "core/util/error.h"
#include "core/util/text_file.h"
#include "ui/studio_ui.h"

namespace {

namespace options = blendmap::app::options;
using options::UsageError;

const char* kSynopsis =
    "blendmap-studio [--rig PATH --take PATH [--map PATH] [--truth PATH]] [--session FILE] [options]\n"
    "       blendmap-studio --screenshot out.png [--frame N] [--view bp|independent|compare]\n"
    "                       [--coloring poseset|weight:<pose>|error|flips|plain] [--size WxH] [...]";

const char* kExitCodes =
    "exit codes: 0 ok, 1 a file could not be loaded, 2 bad arguments, 3 no display / no OpenGL 3.3, 4 rendering or\n"
    "writing the screenshot failed.";

// A value the studio parses itself (WxH, X,Y, MARKER:VERTEX, a view or colouring name): `parse` throws
// CLI::ValidationError, which parseCommandLine reports like any rejected value.
CLI::Option* addParsed(CLI::App& app, const std::string& name, const std::string& value, const std::string& help,
                       std::function<void(const std::string&)> parse) {
  return app.add_option_function<std::string>("--" + name, std::move(parse), help)
      ->option_text(value)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

// "A<sep>B" as two numbers (integers when `integers`) in [lo1, hi1] and [lo2, hi2]; throws CLI::ValidationError.
std::pair<double, double> numberPair(const std::string& option, const std::string& v, char sep, const std::string& form,
                                     bool integers, double lo1, double hi1, double lo2, double hi2) {
  const size_t c = v.find(sep);
  const std::string a = c == std::string::npos ? v : v.substr(0, c), b = c == std::string::npos ? "" : v.substr(c + 1);
  auto bad = [&](const std::string& x, double lo, double hi) {
    return integers ? !options::checkInteger(x, static_cast<long long>(lo), static_cast<long long>(hi)).empty()
                    : !options::checkReal(x, lo, hi).empty();
  };
  if (c == std::string::npos || bad(a, lo1, hi1) || bad(b, lo2, hi2))
    throw CLI::ValidationError("--" + option, "must be " + form + " with " + (integers ? "integers" : "numbers") +
                                                  " in [" + options::formatNumber(lo1) + ", " +
                                                  options::formatNumber(hi1) + "] and [" + options::formatNumber(lo2) +
                                                  ", " + options::formatNumber(hi2) + "] (got '" + v + "')");
  return {options::toReal(a), options::toReal(b)};
}

int run(int argc, char** argv) {
  using namespace blendmap;
  using namespace options;
  studio::StudioOptions o;
  studio::WindowOptions w;
  CLI::App a(
      "blendmap-studio: look at, tune and export facial retargets (optimized local blendshape mapping).\n\n"
      "With no files it opens the embedded default (the demo rig and take that `blendmap demo` uses).",
      "blendmap-studio");
  setSynopsis(a, kSynopsis);
  a.footer(std::string(kExitCodes) + "\n\nkeyboard and mouse:\n" + ui::keyboardHelp());
  a.set_version_flag("--version", "blendmap-studio 0.1.0");

  a.option_defaults()->group("files");
  add(a, TextOption{"rig", "PATH", "rig folder of OBJs or rig.json"}, o.source.rig);
  add(a, TextOption{"take", "PATH", "marker take (CSV, TRC, C3D, Maya ASCII)"}, o.source.take);
  add(a, TextOption{"map", "PATH", "marker map CSV", "markers named v<index>"}, o.source.map);
  add(a, TextOption{"truth", "PATH", "truth PC2 of the take (dense error, colouring by error against it)"},
      o.source.truth);
  TakeOptions take;
  declare(a, take);
  add(a, TextOption{"session", "FILE", "open a saved session (JSON)"}, o.sessionPath);
  add(a, TextOption{"config-dir", "DIR", "where recent files and the autosave go"}, o.configDir);

  a.option_defaults()->group("solver");
  SolveParamOptions solve;
  declare(a, solve);

  a.option_defaults()->group("view");
  add(a, IntOption{"frame", "N", 0, 0, 1000000000, "start at frame index N (0-based)"}, o.frame);
  addParsed(a, "view", "MODE", "bp, independent or compare", [&](const std::string& v) {
    if (!ui::parseViewMode(v, o.view.mode))
      throw CLI::ValidationError("--view", "must be bp, independent or compare (got '" + v + "')");
  });
  addParsed(a, "coloring,--colouring", "C", "poseset, weight:<pose>, error, flips or plain", [&](const std::string& v) {
    std::string err;
    if (!ui::parseColoring(v, o.view.coloring, &err)) throw CLI::ValidationError("--coloring", err);
  });
  addParsed(a, "size", "WxH", "window size in pixels [1600x900]", [&](const std::string& v) {
    const auto [width, height] = numberPair("size", v, 'x', "WxH", true, 320, 8192, 240, 8192);
    w.width = static_cast<int>(width), w.height = static_cast<int>(height);
  });
  bool unlit = false;
  add(a, FlagOption{"unlit", "draw colours without shading"}, unlit);
  add(a, FlagOption{"wireframe", "draw polygon edges"}, o.view.layers.wireframe);
  addParsed(a, "hide", "LAYERS",
            "comma list of layers to hide: targets, reconstructed, errors, markers (all three), face, metrics",
            [&](const std::string& v) {
              for (const std::string& layer : core::splitFields(v, ',')) {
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
                else if (!layer.empty())
                  throw CLI::ValidationError(
                      "--hide",
                      "unknown layer '" + layer + "' (targets, reconstructed, errors, markers, face, metrics)");
              }
            });

  a.option_defaults()->group("marker map");
  bool mapMode = false;
  add(a, FlagOption{"map-mode", "start in the marker map mode (M), marker names shown"}, mapMode);
  add(a, TextOption{"select-marker", "M", "select marker M in the map mode"}, o.startupMarker);
  std::vector<std::string> remaps;
  a.add_option("--remap", remaps,
               "re-map marker M to rig vertex V once the take is open, as a click would (repeatable)")
      ->option_text("M:V")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);

  a.option_defaults()->group("headless");
  add(a,
      TextOption{"screenshot", "PNG",
                 "render the real window once the frame is solved, write PNG (+ PNG.json describing the viewports, "
                 "their markers on screen and their legends) and exit"},
      w.screenshot);
  add(a,
      FlagOption{"measure",
                 "measure playback frame rate, slider-to-viewport latency and whole-take re-solve time; print JSON "
                 "and exit"},
      w.measure);
  add(a, TextOption{"measure-out", "FILE", "also write that JSON here"}, w.measureOut);
  add(a, RealOption{"timeout", "S", 600.0, 1.0, 1e6, "give up headless runs after S seconds"}, w.timeoutSeconds);
  addParsed(a, "hover", "X,Y", "hover pixel (X, Y) of the first viewport, so the screenshot shows the inspector",
            [&](const std::string& v) {
              const auto [x, y] = numberPair("hover", v, ',', "X,Y", false, 0, 1e5, 0, 1e5);
              w.hoverX = static_cast<float>(x), w.hoverY = static_cast<float>(y);
            });
  add(a, ChoiceOption{"show", "", {"help", "browser"}, "open this window before the screenshot", "none"}, w.showWindow);

  if (!parseCommandLine(a, argsFrom(argc, argv, 1))) return studio::kExitOk;

  o.source.fps = take.fps;
  {
    core::RetargetSetup setup;
    take.applyTo(setup);
    o.source.displacement = setup.alignment.reference;
    o.source.stableMarkers = setup.alignment.stableMarkers;
    o.source.stableChoice = setup.alignment.stable.choice;
    o.source.neutralFrame = setup.alignment.neutralFrame;
    o.source.neutralFrameLast = setup.alignment.neutralFrameLast;
    o.source.costScale = setup.cost.scale;
  }
  solve.applyTo(o.params);
  if (unlit) o.view.layers.lit = false;
  if (mapMode || !o.startupMarker.empty()) o.view.mapEdit.active = true;
  for (const std::string& r : remaps) {
    const size_t c = r.rfind(':');
    const std::string vertex = c == std::string::npos ? "" : r.substr(c + 1);
    if (c == std::string::npos || c == 0 || !checkInteger(vertex, 0, 1000000000).empty())
      throw UsageError(
          "blendmap-studio: --remap must be MARKER:VERTEX with VERTEX an integer in [0, 1000000000] "
          "(got '" +
          r + "')");
    o.startupRemaps.emplace_back(r.substr(0, c), static_cast<int>(toInteger(vertex)));
  }
  o.source.demo = o.source.rig.empty() && o.source.take.empty();
  if (!o.source.demo && (o.source.rig.empty() || o.source.take.empty()))
    throw UsageError("blendmap-studio: --rig and --take go together (or give neither for the embedded default)");
  if (!o.source.demo && !o.sessionPath.empty())
    throw UsageError("blendmap-studio: give either --session or --rig/--take, not both");
  return studio::runStudioWindow(std::move(o), w);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << e.what() << "\n";
    return blendmap::studio::kExitUsage;
  } catch (const blendmap::core::Error& e) {
    std::cerr << "blendmap-studio: " << e.what() << "\n";
    return blendmap::studio::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "blendmap-studio: internal error: " << e.what() << "\n";
    return 5;
  }
}
