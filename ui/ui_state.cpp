#include "ui/ui_state.h"

#include <string_view>
#include <vector>

namespace blendmap::ui {

std::string viewModeName(ViewMode m) {
  return kViewModeNames.str(m);
}

bool parseViewMode(const std::string& s, ViewMode& out, std::string* error) {
  if (const auto m = kViewModeNames.find(s)) return out = *m, true;
  if (error) *error = kViewModeNames.unknown(s);
  return false;
}

std::string coloringName(const Coloring& c) {
  const std::string kind = kColoringKindNames.str(c.kind);
  return c.kind == ColoringKind::Weight ? kind + ":" + c.pose : kind;
}

bool parseColoring(const std::string& s, Coloring& out, std::string* error) {
  // "weight:<pose>" names a pose; every other kind is its bare name.
  const size_t colon = s.find(':');
  const auto kind = kColoringKindNames.find(std::string_view(s).substr(0, colon));
  const bool weight = kind == ColoringKind::Weight;
  if (!kind || weight != (colon != std::string::npos) || (weight && colon + 1 == s.size())) {
    if (error) {
      std::vector<std::string> names = kColoringKindNames.names();
      for (std::string& n : names)
        if (n == kColoringKindNames.name(ColoringKind::Weight)) n += ":<pose>";
      *error = "unknown colouring '" + s + "' (use " + core::joinNames(names) + ")";
    }
    return false;
  }
  out = Coloring{*kind, weight ? s.substr(colon + 1) : std::string()};
  return true;
}

}  // namespace blendmap::ui
