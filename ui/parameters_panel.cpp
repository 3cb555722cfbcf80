// The Parameters panel: the solver, k_s and k_t (logarithmic sliders with typed entries), the BP sweep cap and
// damping. A change calls Actions::setParams, which re-solves the visible frame at once and the take behind it;
// the panel shows how long those took.

#include <imgui.h>

#include <string>

#include "ui/panels.h"
#include "ui/widgets.h"

namespace blendmap::ui {

namespace {

std::string solverLabel(core::SolverKind k) {
  const std::string n = core::solverName(k);
  if (n == "bp") return "BP (Ma et al. 2008)";
  if (n == "independent") return "independent (Pighin & Lewis)";
  return n;
}

}  // namespace

void parametersPanel(StudioUi& ui) {
  const StudioModel& m = *ui.model;
  core::SolveParams& p = *ui.params;
  if (ImGui::CollapsingHeader("Parameters", ImGuiTreeNodeFlags_DefaultOpen)) {
    bool changed = false;
    // Every solver the library knows (solverName answers "?" past the last one).
    ImGui::SetNextItemWidth(-60);
    if (ImGui::BeginCombo("solver", solverLabel(p.solver).c_str())) {
      for (int k = 0; k < 16; ++k) {
        const auto kind = static_cast<core::SolverKind>(k);
        if (core::solverName(kind) == "?") break;
        if (ImGui::Selectable(solverLabel(kind).c_str(), kind == p.solver)) p.solver = kind, changed = true;
      }
      ImGui::EndCombo();
    }
    changed |=
        logParameter("k_s", &p.ks, "spatial smoothness: the cost of neighbouring features using different pose sets");
    changed |=
        logParameter("k_t", &p.kt, "temporal smoothness: the cost of a feature changing its pose set between frames");
    int sweeps = p.bp.maxSweeps;
    ImGui::SetNextItemWidth(-60);
    if (ImGui::SliderInt("sweeps", &sweeps, 1, 50)) p.bp.maxSweeps = sweeps, changed = true;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("cap on forward+backward BP sweeps per frame");
    float damping = static_cast<float>(p.bp.damping);
    ImGui::SetNextItemWidth(-60);
    if (ImGui::SliderFloat("damping", &damping, 0.0f, 0.95f, "%.2f")) p.bp.damping = damping, changed = true;
    if (changed) ui.actions->setParams(p);
    if (m.lastVisibleSolveMs >= 0) ImGui::TextDisabled("visible frame re-solved in %.1f ms", m.lastVisibleSolveMs);
    if (m.lastTakeSolveSeconds >= 0)
      ImGui::TextDisabled("whole take re-solved in %s", duration(m.lastTakeSolveSeconds).c_str());
  }
}

}  // namespace blendmap::ui
