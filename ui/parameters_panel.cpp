// The Parameters panel: the solver, k_s and k_t (logarithmic sliders with typed entries) with their absolute values
// under the cost scale in use, the BP sweep cap and damping. A change calls Actions::setParams, which re-solves the
// visible frame at once and the take behind it; the panel shows how long those took.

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
    {
      // k is relative to sigma^2 (per patch marker); what it weighs in squared rig units, and in method.md's rig
      // normalisation, is what lets two takes' settings be compared.
      const CostScaleModel& c = m.costScale;
      ImGui::BeginGroup();
      ImGui::TextDisabled("relative to the %s scale; absolute:", c.scale.c_str());
      ImGui::TextDisabled("k_s %.3g  k_t %.3g", p.ks * c.sigma2, p.kt * c.sigma2);
      ImGui::EndGroup();
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "k_s and k_t are relative to sigma^2 = %.4g squared rig units (%s).\n"
            "Absolute: k_s %.4g, k_t %.4g squared rig units per patch marker.\n"
            "In method.md's rig units (sigma^2 = %.4g): k_s %.3g, k_t %.3g.\n"
            "The take's median patch motion: %.4g.",
            c.sigma2,
            c.scale == "take"  ? "the take's own motion"
            : c.scale == "rig" ? "the rig's poses"
                               : "raw",
            p.ks * c.sigma2, p.kt * c.sigma2, c.rigSigma2, p.ks * c.sigma2 / c.rigSigma2, p.kt * c.sigma2 / c.rigSigma2,
            c.takeSigma2);
    }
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
