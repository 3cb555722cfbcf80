// What is drawn over the viewports: each solver's frame and take metrics in the top-left corner, the status line
// (or the export's progress) at the bottom, and the loading box in the middle while a document loads.

#include <imgui.h>

#include <string>

#include "ui/panels.h"

namespace blendmap::ui {

namespace {

void metricsOverlay(int index, const render::ViewRect& r, const SolverView& sv) {
  ImGui::SetNextWindowPos(ImVec2(r.x + 8.0f, r.y + 8.0f));
  ImGui::SetNextWindowBgAlpha(0.62f);
  const std::string id = "##metrics" + std::to_string(index);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                 ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoMove;
  if (ImGui::Begin(id.c_str(), nullptr, flags)) {
    ImGui::TextColored(ImVec4(1, 0.85f, 0.4f, 1), "%s", sv.name.c_str());
    const FrameMetrics& f = sv.frame;
    if (!f.valid) {
      ImGui::TextDisabled("not solved yet");
    } else {
      if (f.stale) ImGui::TextColored(ImVec4(1, 0.6f, 0.3f, 1), "stale: re-solving with the new parameters");
      ImGui::Text("frame   energy %.3g   flips %d", f.energy, f.flips);
      ImGui::Text("        %d pose sets, %d poses", f.poseSets, f.poses);
      ImGui::Text("        marker RMS %.3g", f.markerRms);
      if (f.denseRms >= 0) ImGui::Text("        dense RMS %.3g", f.denseRms);
    }
    const TakeMetricsModel& t = sv.take;
    if (t.solvedFrames > 0) {
      ImGui::Text("take    flips %.3f   edge disc. %.3f", t.labelFlips, t.edgeDiscontinuity);
      ImGui::Text("        poses/frame %.1f   marker RMS %.3g", t.posesPerFrame, t.markerRms);
      if (t.denseRms >= 0) ImGui::Text("        dense RMS %.3g (do-nothing %.3g)", t.denseRms, t.denseRmsDoNothing);
      if (t.solvedFrames < t.totalFrames)
        ImGui::TextDisabled("        over %d/%d frames", t.solvedFrames, t.totalFrames);
    }
  }
  ImGui::End();
}

}  // namespace

void viewportOverlays(StudioUi& ui, const StudioLayout& layout) {
  const StudioModel& m = *ui.model;
  const std::vector<render::ViewRect>& rects = layout.views;
  if (ui.view->showMetrics && m.hasDocument) {
    if (ui.view->mode == ViewMode::Compare) {
      metricsOverlay(0, rects[0], m.bp);
      metricsOverlay(1, rects[1], m.independent);
    } else {
      metricsOverlay(0, rects[0], ui.view->mode == ViewMode::Independent ? m.independent : m.bp);
    }
  }
  const int vx = layout.area.x, vy = layout.area.y, vw = layout.area.width, vh = layout.area.height;
  // Status line at the bottom of the viewport area.
  if (!m.statusLine.empty() || m.exporting) {
    ImGui::SetNextWindowPos(ImVec2(vx + 8.0f, vy + vh - 8.0f), 0, ImVec2(0, 1));
    ImGui::SetNextWindowBgAlpha(0.55f);
    if (ImGui::Begin("##status", nullptr,
                     ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                         ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                         ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs)) {
      if (m.exporting) {
        ImGui::TextUnformatted(m.exportText.c_str());
        ImGui::ProgressBar(static_cast<float>(m.exportProgress), ImVec2(260, 0));
      } else {
        ImGui::TextUnformatted(m.statusLine.c_str());
      }
    }
    ImGui::End();
  }
  if (m.loading) {
    ImGui::SetNextWindowPos(ImVec2(vx + vw * 0.5f, vy + vh * 0.5f), 0, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(380, 0));
    if (ImGui::Begin("Loading", nullptr,
                     ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                         ImGuiWindowFlags_NoMove)) {
      ImGui::TextUnformatted(m.loadStage.c_str());
      ImGui::ProgressBar(static_cast<float>(m.loadProgress), ImVec2(-1, 0));
      ImGui::TextDisabled("the window stays usable while this loads");
    }
    ImGui::End();
  }
}

}  // namespace blendmap::ui
