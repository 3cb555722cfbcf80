// What is drawn around and over the viewports: each solver's frame and take metrics in the strip above its viewport
// (never over the face), the status line (or the export's progress) at the bottom, and the loading box in the
// middle while a document loads.

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "ui/panels.h"
#include "ui/widgets.h"

namespace blendmap::ui {

namespace {

std::string frameLine(const SolverView& sv) {
  const FrameMetrics& f = sv.frame;
  if (!f.valid) return "not solved yet";
  std::string line = std::string(f.stale ? "stale, " : "") + "frame: energy " + fmt("%.3g", f.energy) + ", flips " +
                     std::to_string(f.flips) + ", " + std::to_string(f.poseSets) + " sets / " +
                     std::to_string(f.poses) + " poses, marker RMS " + fmt("%.3g", f.markerRms);
  if (f.denseRms >= 0) line += ", dense " + fmt("%.3g", f.denseRms);
  return line;
}

std::string takeLine(const SolverView& sv) {
  const TakeMetricsModel& t = sv.take;
  if (t.solvedFrames <= 0) return "";
  std::string line = "take: flips " + fmt("%.3f", t.labelFlips) + ", edge disc. " + fmt("%.3f", t.edgeDiscontinuity) +
                     ", poses/frame " + fmt("%.1f", t.posesPerFrame) + ", marker RMS " + fmt("%.3g", t.markerRms);
  if (t.denseRms >= 0)
    line += ", dense " + fmt("%.3g", t.denseRms) + " (do-nothing " + fmt("%.3g", t.denseRmsDoNothing) + ")";
  if (t.solvedFrames < t.totalFrames)
    line += ", over " + std::to_string(t.solvedFrames) + "/" + std::to_string(t.totalFrames) + " frames";
  return line;
}

constexpr float kPadX = 6.0f, kPadY = 3.0f, kLineGap = 1.0f;

/// Height of a strip `width` pixels wide holding `sv`'s lines, wrapped as TextWrapped wraps them.
float stripHeight(const SolverView& sv, float width) {
  const float wrap = std::max(40.0f, width - 2 * kPadX);
  const float nameW = ImGui::CalcTextSize((sv.name + " ").c_str()).x;
  float h = ImGui::CalcTextSize(frameLine(sv).c_str(), nullptr, false, std::max(20.0f, wrap - nameW)).y;
  const std::string take = takeLine(sv);
  if (!take.empty()) h += kLineGap + ImGui::CalcTextSize(take.c_str(), nullptr, false, wrap).y;
  return std::ceil(h + 2 * kPadY + 2);
}

void metricsStrip(int index, const render::ViewRect& r, const SolverView& sv) {
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(r.x), static_cast<float>(r.y)));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(r.width), static_cast<float>(r.height)));
  ImGui::SetNextWindowBgAlpha(1.0f);
  const std::string id = "##metrics" + std::to_string(index);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav |
                                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoBringToFrontOnFocus;
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(kPadX, kPadY));
  ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(6, kLineGap));
  if (ImGui::Begin(id.c_str(), nullptr, flags)) {
    ImGui::TextColored(ImVec4(1, 0.85f, 0.4f, 1), "%s", sv.name.c_str());
    ImGui::SameLine();
    ImGui::TextWrapped("%s", frameLine(sv).c_str());
    const std::string take = takeLine(sv);
    if (!take.empty()) ImGui::TextWrapped("%s", take.c_str());
  }
  ImGui::End();
  ImGui::PopStyleVar(2);
}

}  // namespace

float metricsStripHeight(const StudioUi& ui, const std::vector<render::ViewRect>& views) {
  const StudioModel& m = *ui.model;
  if (!ui.view->showMetrics || !m.hasDocument || views.empty()) return 0.0f;
  if (ui.view->mode == ViewMode::Compare && views.size() == 2)
    return std::max(stripHeight(m.bp, views[0].width), stripHeight(m.independent, views[1].width));
  return stripHeight(ui.view->mode == ViewMode::Independent ? m.independent : m.bp, views[0].width);
}

void viewportOverlays(StudioUi& ui, const StudioLayout& layout) {
  const StudioModel& m = *ui.model;
  const std::vector<render::ViewRect>& rects = layout.views;
  const std::vector<render::ViewRect>& strips = layout.strips;
  if (ui.view->showMetrics && m.hasDocument && strips.size() == rects.size() && !strips.empty() &&
      strips[0].height > 0) {
    if (ui.view->mode == ViewMode::Compare && strips.size() == 2) {
      metricsStrip(0, strips[0], m.bp);
      metricsStrip(1, strips[1], m.independent);
    } else {
      metricsStrip(0, strips[0], ui.view->mode == ViewMode::Independent ? m.independent : m.bp);
    }
  }
  const int vx = layout.area.x, vy = layout.area.y, vw = layout.area.width, vh = layout.area.height;
  // Status line at the bottom of the viewport area; not while the file browser is open, whose name field and
  // buttons it would cover (the browser shows its own errors).
  const bool browsing = ui.browser && ui.browser->purpose != BrowsePurpose::None;
  if ((!m.statusLine.empty() || m.exporting) && !browsing) {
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
