// The Parameters panel: the solver, k_s and k_t (logarithmic sliders with typed entries), the BP sweep cap and
// damping. A change calls Actions::setParams, which re-solves the visible frame at once and the take behind it;
// the panel shows how long those took.

#include <imgui.h>

#include <string>

#include "core/retarget/solve_limits.h"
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
  namespace lim = core::limits;
  const StudioModel& m = *ui.model;
  core::SolveParams& p = *ui.params;
  if (ImGui::CollapsingHeader("Parameters", ImGuiTreeNodeFlags_DefaultOpen)) {
    bool changed = false;
    ImGui::SetNextItemWidth(-60);
    if (ImGui::BeginCombo("solver", solverLabel(p.solver).c_str())) {
      for (const std::string& name : core::kSolverKindNames.names()) {
        const core::SolverKind kind = core::kSolverKindNames.parse(name);
        if (ImGui::Selectable(solverLabel(kind).c_str(), kind == p.solver)) p.solver = kind, changed = true;
      }
      ImGui::EndCombo();
    }
    changed |= logParameter("k_s", &p.ks, lim::kKs.min, lim::kKs.max,
                            "spatial smoothness: the cost of neighbouring features using different pose sets");
    changed |= logParameter("k_t", &p.kt, lim::kKt.min, lim::kKt.max,
                            "temporal smoothness: the cost of a feature changing its pose set between frames");
    int sweeps = p.bp.maxSweeps;
    ImGui::SetNextItemWidth(-60);
    // The ranges are the command line's and the session's (core/retarget/solve_limits.h); logarithmic so the
    // useful 1-50 sweeps keep most of the slider.
    if (ImGui::SliderInt("sweeps", &sweeps, static_cast<int>(lim::kMaxSweeps.min),
                         static_cast<int>(lim::kMaxSweeps.max), "%d",
                         ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp))
      p.bp.maxSweeps = sweeps, changed = true;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("cap on forward+backward BP sweeps per frame");
    float damping = static_cast<float>(p.bp.damping);
    ImGui::SetNextItemWidth(-60);
    if (ImGui::SliderFloat("damping", &damping, static_cast<float>(lim::kDamping.min),
                           static_cast<float>(lim::kDamping.max), "%.3f", ImGuiSliderFlags_AlwaysClamp))
      p.bp.damping = damping, changed = true;
    if (changed) ui.actions->setParams(p);
    if (m.lastVisibleSolveMs >= 0) ImGui::TextDisabled("visible frame re-solved in %.1f ms", m.lastVisibleSolveMs);
    if (m.lastTakeSolveSeconds >= 0)
      ImGui::TextDisabled("whole take re-solved in %s", duration(m.lastTakeSolveSeconds).c_str());
  }
}

}  // namespace blendmap::ui
