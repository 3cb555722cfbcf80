#include "ui/ui_state.h"

namespace blendmap::ui {

std::string viewModeName(ViewMode m) {
  switch (m) {
    case ViewMode::Bp:
      return "bp";
    case ViewMode::Independent:
      return "independent";
    case ViewMode::Compare:
      return "compare";
  }
  return "bp";
}

bool parseViewMode(const std::string& s, ViewMode& out) {
  if (s == "bp") return out = ViewMode::Bp, true;
  if (s == "independent" || s == "baseline") return out = ViewMode::Independent, true;
  if (s == "compare") return out = ViewMode::Compare, true;
  return false;
}

std::string coloringName(const Coloring& c) {
  switch (c.kind) {
    case ColoringKind::PoseSet:
      return "poseset";
    case ColoringKind::Weight:
      return "weight:" + c.pose;
    case ColoringKind::Error:
      return "error";
    case ColoringKind::Flips:
      return "flips";
    case ColoringKind::Plain:
      return "plain";
  }
  return "poseset";
}

bool parseColoring(const std::string& s, Coloring& out, std::string* error) {
  Coloring c;
  if (s == "poseset")
    c.kind = ColoringKind::PoseSet;
  else if (s == "error")
    c.kind = ColoringKind::Error;
  else if (s == "flips")
    c.kind = ColoringKind::Flips;
  else if (s == "plain")
    c.kind = ColoringKind::Plain;
  else if (s.rfind("weight:", 0) == 0 && s.size() > 7) {
    c.kind = ColoringKind::Weight;
    c.pose = s.substr(7);
  } else {
    if (error) *error = "unknown colouring '" + s + "' (use poseset, weight:<pose>, error, flips or plain)";
    return false;
  }
  out = c;
  return true;
}

}  // namespace blendmap::ui
