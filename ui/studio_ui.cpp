#include "ui/studio_ui.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

namespace blendmap::ui {

namespace {

ImU32 rgbU32(const Rgb& c, float alpha = 1.0f) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], alpha));
}
ImVec4 rgbVec(const Rgb& c) {
  return ImVec4(c[0], c[1], c[2], 1.0f);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string duration(double s) {
  if (s < 0) return "?";
  if (s < 1.0) return fmt("%.0f ms", s * 1000.0);
  if (s < 120.0) return fmt("%.1f s", s);
  return fmt("%.0f min", s / 60.0);
}

std::string solverLabel(core::SolverKind k) {
  const std::string n = core::solverName(k);
  if (n == "bp") return "BP (Ma et al. 2008)";
  if (n == "independent") return "independent (Pighin & Lewis)";
  return n;
}

/// k_s / k_t: a logarithmic slider and a typed entry beside it. True when the value changed.
bool logParameter(const char* label, double* v, const char* help) {
  ImGui::PushID(label);
  bool changed = false;
  float f = static_cast<float>(std::max(*v, 1e-3));
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.58f);
  if (ImGui::SliderFloat("##slider", &f, 1e-3f, 100.0f, "%.4g", ImGuiSliderFlags_Logarithmic)) {
    *v = f;
    changed = true;
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.6f);
  double typed = *v;
  if (ImGui::InputDouble("##typed", &typed, 0.0, 0.0, "%.4g", ImGuiInputTextFlags_EnterReturnsTrue) && typed >= 0.0 &&
      typed <= 1e6) {
    *v = typed;
    changed = true;
  }
  ImGui::SameLine();
  ImGui::TextUnformatted(label);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", help);
  ImGui::PopID();
  return changed;
}

/// Multi-series plot over frames with the current frame marked; click or drag to scrub. Returns true on scrub.
bool plotFrames(const char* id, const std::vector<const std::vector<float>*>& series, const std::vector<Rgb>& colors,
                int numFrames, int frame, float height, const std::string& label, int& scrubTo,
                bool fixedUnit = false) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = std::max(10.0f, ImGui::GetContentRegionAvail().x);
  ImGui::InvisibleButton(id, ImVec2(w, height));
  bool scrub = false;
  if (ImGui::IsItemActive() && numFrames > 0) {
    scrubTo = std::clamp(static_cast<int>((ImGui::GetIO().MousePos.x - p.x) / w * numFrames), 0, numFrames - 1);
    scrub = true;
  }
  dl->AddRectFilled(p, ImVec2(p.x + w, p.y + height), IM_COL32(24, 26, 32, 255));
  float lo = 0.0f, hi = fixedUnit ? 1.0f : 0.0f;
  if (!fixedUnit)
    for (const auto* s : series)
      for (float v : *s)
        if (std::isfinite(v)) hi = std::max(hi, v), lo = std::min(lo, v);
  if (hi <= lo) hi = lo + 1.0f;
  if (numFrames > 1)
    for (size_t k = 0; k < series.size(); ++k) {
      const auto& s = *series[k];
      ImVec2 prev;
      bool havePrev = false;
      for (int f = 0; f < numFrames && f < static_cast<int>(s.size()); ++f) {
        if (!std::isfinite(s[f])) {
          havePrev = false;
          continue;
        }
        const ImVec2 q(p.x + w * f / (numFrames - 1), p.y + height - 2 - (height - 4) * (s[f] - lo) / (hi - lo));
        if (havePrev) dl->AddLine(prev, q, rgbU32(colors[k % colors.size()]), 1.5f);
        prev = q;
        havePrev = true;
      }
    }
  if (numFrames > 1) {
    const float x = p.x + w * frame / (numFrames - 1);
    dl->AddLine(ImVec2(x, p.y), ImVec2(x, p.y + height), IM_COL32(255, 255, 255, 200), 1.0f);
  }
  const std::string text = label + (fixedUnit ? "" : "  (max " + fmt("%.3g", hi) + ")");
  dl->AddText(ImVec2(p.x + 4, p.y + 2), IM_COL32(200, 200, 210, 255), text.c_str());
  return scrub;
}

/// The solve-state strip: one cell per frame (grey stale, light green preview, amber in progress, green solved),
/// orange ticks at label pops, a white line at the current frame. Drag to scrub.
bool timelineStrip(const TimelineModel& tl, int frame, float height, int& scrubTo) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float w = std::max(10.0f, ImGui::GetContentRegionAvail().x);
  ImGui::InvisibleButton("##strip", ImVec2(w, height));
  const int n = tl.numFrames;
  bool scrub = false;
  if (ImGui::IsItemActive() && n > 0) {
    scrubTo = std::clamp(static_cast<int>((ImGui::GetIO().MousePos.x - p.x) / w * n), 0, n - 1);
    scrub = true;
  }
  dl->AddRectFilled(p, ImVec2(p.x + w, p.y + height), IM_COL32(40, 42, 48, 255));
  for (int f = 0; f < n && f < static_cast<int>(tl.status.size()); ++f) {
    ImU32 c = IM_COL32(85, 88, 96, 255);
    switch (tl.status[f]) {
      case FrameStatus::Stale:
        c = IM_COL32(85, 88, 96, 255);
        break;
      case FrameStatus::Preview:
        c = IM_COL32(150, 210, 160, 255);
        break;
      case FrameStatus::InProgress:
        c = IM_COL32(235, 175, 40, 255);
        break;
      case FrameStatus::Solved:
        c = IM_COL32(60, 170, 90, 255);
        break;
    }
    const float x0 = p.x + w * f / n, x1 = p.x + w * (f + 1) / n;
    dl->AddRectFilled(ImVec2(x0, p.y + 6), ImVec2(std::max(x1, x0 + 1), p.y + height), c);
  }
  for (int f : tl.pops) {
    const float x = p.x + w * (f + 0.5f) / std::max(1, n);
    dl->AddLine(ImVec2(x, p.y), ImVec2(x, p.y + 6), IM_COL32(255, 130, 40, 255), 1.0f);
  }
  if (n > 0) {
    const float x = p.x + w * (frame + 0.5f) / n;
    dl->AddRectFilled(ImVec2(x - 1, p.y), ImVec2(x + 1, p.y + height), IM_COL32(255, 255, 255, 255));
  }
  return scrub;
}

void colorBarWidget(const ColorBar& bar, float width) {
  if (!bar.visible || bar.colors.empty()) return;
  ImGui::TextUnformatted(bar.title.c_str());
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float h = 14.0f;
  const int n = static_cast<int>(bar.colors.size());
  for (int k = 0; k + 1 < n; ++k) {
    const float x0 = p.x + width * k / (n - 1), x1 = p.x + width * (k + 1) / (n - 1);
    dl->AddRectFilledMultiColor(ImVec2(x0, p.y), ImVec2(x1, p.y + h), rgbU32(bar.colors[k]), rgbU32(bar.colors[k + 1]),
                                rgbU32(bar.colors[k + 1]), rgbU32(bar.colors[k]));
  }
  ImGui::Dummy(ImVec2(width, h));
  ImGui::Text("%s", fmt("%.3g", bar.min).c_str());
  const std::string hi =
      fmt("%.3g", bar.max) + (bar.max > bar.min && bar.title.find("error") != std::string::npos ? "+" : "");
  ImGui::SameLine(std::max(0.0f, width - ImGui::CalcTextSize(hi.c_str()).x));
  ImGui::TextUnformatted(hi.c_str());
}

void legendTable(const SolverView& sv, float height) {
  const int n = static_cast<int>(sv.legend.size());
  const LegendScope& scope = sv.legendScope;
  if (scope.inView) {
    ImGui::Text("%s: %d pose set%s in view", sv.name.c_str(), n, n == 1 ? "" : "s");
    ImGui::TextDisabled("%d on the face; %.0f%% of the face in view", scope.setsOnFace, 100.0 * scope.visibleShare);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(
          "The legend counts the face vertices this viewport shows (in the frustum, facing the camera,\n"
          "not hidden): \"view\" is each set's share of the visible face's area.");
  } else {
    ImGui::Text("%s: %d pose set%s on the face", sv.name.c_str(), n, n == 1 ? "" : "s");
  }
  if (ImGui::BeginTable(("legend" + sv.name).c_str(), 3,
                        ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV,
                        ImVec2(0, height))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 18.0f);
    ImGui::TableSetupColumn("neutral + poses", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn(sv.legendScope.inView ? "view" : "face", ImGuiTableColumnFlags_WidthFixed, 44.0f);
    ImGui::TableHeadersRow();
    for (size_t k = 0; k < sv.legend.size(); ++k) {
      const LegendEntry& e = sv.legend[k];
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::PushID(static_cast<int>(k));
      ImGui::ColorButton("##c", rgbVec(e.color), ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_NoBorder,
                         ImVec2(14, 14));
      ImGui::PopID();
      ImGui::TableSetColumnIndex(1);
      ImGui::Text("%s + %s", e.poseA.c_str(), e.poseB.c_str());
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s + %s\n%d feature%s, %.1f%% of the %s", e.poseA.c_str(), e.poseB.c_str(), e.features,
                          e.features == 1 ? "" : "s", 100.0 * e.coverage,
                          sv.legendScope.inView ? "visible face" : "face");
      ImGui::TableSetColumnIndex(2);
      ImGui::Text("%4.1f%%", 100.0 * e.coverage);
    }
    ImGui::EndTable();
  }
}

void metricsOverlay(int index, const render::ViewRect& r, const SolverView& sv, bool compare) {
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
    (void)compare;
  }
  ImGui::End();
}

void menuBar(StudioUi& ui) {
  const StudioModel& m = *ui.model;
  FileBrowserState& b = *ui.browser;
  const std::string start = m.sessionPath.empty() ? "" : std::filesystem::path(m.sessionPath).parent_path().string();
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open rig...")) openBrowser(b, BrowsePurpose::OpenRig, start);
    if (ImGui::MenuItem("Open take...")) openBrowser(b, BrowsePurpose::OpenTake, start);
    if (ImGui::MenuItem("Open marker map...", nullptr, false, m.hasDocument))
      openBrowser(b, BrowsePurpose::OpenMap, start);
    if (ImGui::MenuItem("Open truth cache...", nullptr, false, m.hasDocument))
      openBrowser(b, BrowsePurpose::OpenTruth, start);
    if (ImGui::MenuItem("Open session...", "Ctrl+O")) openBrowser(b, BrowsePurpose::OpenSession, start);
    if (ImGui::MenuItem("Open the embedded default")) ui.actions->openDemo();
    if (ImGui::BeginMenu("Recent", !m.recentFiles.empty())) {
      for (const auto& r : m.recentFiles)
        if (ImGui::MenuItem(r.c_str())) {
          const std::string ext = std::filesystem::path(r).extension().string();
          if (r.find(".json") != std::string::npos && r.find("session") != std::string::npos)
            ui.actions->open(FileKind::Session, r);
          else if (std::filesystem::is_directory(r) || std::filesystem::path(r).filename() == "rig.json")
            ui.actions->open(FileKind::Rig, r);
          else if (ext == ".pc2")
            ui.actions->open(FileKind::Truth, r);
          else
            ui.actions->open(FileKind::Take, r);
        }
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Save session", "Ctrl+S", false, m.hasDocument)) {
      if (m.sessionPath.empty())
        openBrowser(b, BrowsePurpose::SaveSession, start);
      else
        ui.actions->saveSession("");
    }
    if (ImGui::MenuItem("Save session as...", nullptr, false, m.hasDocument))
      openBrowser(b, BrowsePurpose::SaveSession, start);
    if (ImGui::MenuItem("Save marker map...", nullptr, false, m.hasDocument && !m.mapEditor.rebuilding))
      openBrowser(b, BrowsePurpose::SaveMap, m.mapEditor.mapPath);
    if (ImGui::BeginMenu("Export", m.hasDocument)) {
      if (ImGui::MenuItem("BP result (labels, curves, mesh cache, report)..."))
        openBrowser(b, BrowsePurpose::ExportBp, start);
      if (ImGui::MenuItem("Baseline result (independent)...")) openBrowser(b, BrowsePurpose::ExportBaseline, start);
      if (ImGui::MenuItem("Viewport PNG...")) openBrowser(b, BrowsePurpose::ExportPng, start);
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) ui.actions->requestQuit();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    ViewState& v = *ui.view;
    bool changed = false;
    if (ImGui::MenuItem("BP", "B", v.mode == ViewMode::Bp)) v.mode = ViewMode::Bp, changed = true;
    if (ImGui::MenuItem("Independent baseline", "B", v.mode == ViewMode::Independent))
      v.mode = ViewMode::Independent, changed = true;
    if (ImGui::MenuItem("Compare side by side", "C", v.mode == ViewMode::Compare))
      v.mode = ViewMode::Compare, changed = true;
    ImGui::Separator();
    if (ImGui::MenuItem("Pose sets", "P", v.coloring.kind == ColoringKind::PoseSet))
      v.coloring.kind = ColoringKind::PoseSet, changed = true;
    if (ImGui::MenuItem("Weight of a pose", nullptr, v.coloring.kind == ColoringKind::Weight)) {
      v.coloring.kind = ColoringKind::Weight;
      if (v.coloring.pose.empty() && !m.poseNames.empty()) v.coloring.pose = m.poseNames.front();
      changed = true;
    }
    if (ImGui::MenuItem("Fit error", "E", v.coloring.kind == ColoringKind::Error))
      v.coloring.kind = ColoringKind::Error, changed = true;
    if (ImGui::MenuItem("Label changes", nullptr, v.coloring.kind == ColoringKind::Flips))
      v.coloring.kind = ColoringKind::Flips, changed = true;
    if (ImGui::MenuItem("Plain", nullptr, v.coloring.kind == ColoringKind::Plain))
      v.coloring.kind = ColoringKind::Plain, changed = true;
    ImGui::Separator();
    changed |= ImGui::MenuItem("Face", nullptr, &v.layers.mesh);
    changed |= ImGui::MenuItem("Wireframe", "W", &v.layers.wireframe);
    changed |= ImGui::MenuItem("Shading", nullptr, &v.layers.lit);
    changed |= ImGui::MenuItem("Target markers", nullptr, &v.layers.targets);
    changed |= ImGui::MenuItem("Reconstructed markers", nullptr, &v.layers.reconstructed);
    changed |= ImGui::MenuItem("Error vectors", nullptr, &v.layers.errors);
    changed |= ImGui::MenuItem("Metrics overlay", nullptr, &v.showMetrics);
    if (ImGui::MenuItem("Marker map mode", "M", &v.mapEdit.active)) {
      if (!v.mapEdit.active) v.mapEdit.pickingVertex = false;
      changed = true;
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Front", "1")) ui.actions->cameraPreset(false);
    if (ImGui::MenuItem("Side", "3")) ui.actions->cameraPreset(true);
    if (ImGui::MenuItem("Frame the face", "F")) ui.actions->frameFace();
    if (changed) ui.actions->viewChanged();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    const std::string undo = "Undo marker map edit" + (m.mapEditor.canUndo ? " (" + m.mapEditor.undoText + ")" : "");
    if (ImGui::MenuItem(undo.c_str(), "Ctrl+Z", false, m.mapEditor.canUndo)) ui.actions->undoMapEdit();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Keyboard and mouse", "H")) ui.view->showHelp = true;
    ImGui::EndMenu();
  }
  // Right side: document and save state.
  const std::string right =
      m.documentName + (m.unsaved ? "  (unsaved changes)" : "") + (m.fps > 0 ? "   " + fmt("%.0f fps", m.fps) : "");
  ImGui::SameLine(std::max(0.0f, ImGui::GetWindowWidth() - ImGui::CalcTextSize(right.c_str()).x - 16));
  ImGui::TextDisabled("%s", right.c_str());
  ImGui::EndMainMenuBar();
}

/// The Marker map panel: the mode, the selected marker, the list, undo and save.
void mapPanel(StudioUi& ui) {
  const StudioModel& m = *ui.model;
  const MapEditorModel& mm = m.mapEditor;
  MapEditState& me = ui.view->mapEdit;
  FileBrowserState& b = *ui.browser;
  ImGui::SetNextItemOpen(me.active, ImGuiCond_Always);
  const std::string header = std::string("Marker map") +
                             (mm.edited ? " (" + std::to_string(mm.edited) + " moved)" : "") +
                             (mm.unsaved ? " *" : "") + "###mapheader";
  const bool open = ImGui::CollapsingHeader(header.c_str());
  if (open != me.active) {
    me.active = open;
    if (!open) me.pickingVertex = false;
    ui.actions->viewChanged();
  }
  if (!open || !m.hasDocument) return;
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.85f, 0.4f, 1));
  ImGui::TextWrapped("%s", mm.hint.c_str());
  ImGui::PopStyleColor();
  if (mm.rebuilding) {
    ImGui::ProgressBar(static_cast<float>(mm.rebuildProgress), ImVec2(-1, 0),
                       ("rebuilding: " + mm.rebuildStage).c_str());
  }
  const int nm = static_cast<int>(mm.markers.size());
  if (me.marker >= 0 && me.marker < nm) {
    const int k = me.marker;
    ImGui::Text("%s: vertex %d", mm.markers[k].c_str(), mm.vertices[k]);
    if (mm.vertices[k] != mm.fileVertices[k]) {
      ImGui::SameLine();
      ImGui::TextDisabled("(file: %d)", mm.fileVertices[k]);
    }
    if (k < static_cast<int>(mm.error.size()) && std::isfinite(mm.error[k]))
      ImGui::Text("target to vertex on this frame: %.3f", mm.error[k]);
    if (k < static_cast<int>(mm.heldOut.size()) && mm.heldOut[k]) ImGui::TextDisabled("held out (not a feature)");
    if (ImGui::Button(me.pickingVertex ? "Picking... (Esc)" : "Re-pick vertex")) me.pickingVertex = !me.pickingVertex;
    ImGui::SameLine();
    if (ImGui::Button("Deselect")) ui.actions->selectMapMarker(-1);
  }
  ImGui::BeginDisabled(!mm.canUndo);
  if (ImGui::Button("Undo")) ui.actions->undoMapEdit();
  ImGui::EndDisabled();
  if (mm.canUndo && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Ctrl+Z: undo %s", mm.undoText.c_str());
  ImGui::SameLine();
  ImGui::BeginDisabled(mm.rebuilding);
  if (ImGui::Button("Save map...")) openBrowser(b, BrowsePurpose::SaveMap, mm.mapPath);
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Checkbox("names", &me.showNames)) ui.actions->viewChanged();
  ImGui::TextDisabled("%s%s",
                      mm.mapPath.empty() ? "map: the take's own"
                                         : ("map: " + std::filesystem::path(mm.mapPath).filename().string()).c_str(),
                      mm.unsaved ? ", unsaved edits" : "");
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##mapfilter", "filter markers", &me.filter);
  const float listH = std::min(220.0f, ImGui::GetTextLineHeightWithSpacing() * (nm + 1.5f));
  if (ImGui::BeginTable("maplist", 3, ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV,
                        ImVec2(0, listH))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("marker", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("vertex", ImGuiTableColumnFlags_WidthFixed, 62.0f);
    ImGui::TableSetupColumn("error", ImGuiTableColumnFlags_WidthFixed, 52.0f);
    ImGui::TableHeadersRow();
    for (int k = 0; k < nm; ++k) {
      if (!me.filter.empty() && mm.markers[k].find(me.filter) == std::string::npos) continue;
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      const bool moved = mm.vertices[k] != mm.fileVertices[k];
      const std::string label = mm.markers[k] + (moved ? " *" : "") + "##m" + std::to_string(k);
      if (ImGui::Selectable(label.c_str(), me.marker == k, ImGuiSelectableFlags_SpanAllColumns))
        ui.actions->selectMapMarker(k);
      ImGui::TableSetColumnIndex(1);
      ImGui::Text("%d", mm.vertices[k]);
      ImGui::TableSetColumnIndex(2);
      if (k < static_cast<int>(mm.error.size()) && std::isfinite(mm.error[k]))
        ImGui::Text("%.3f", mm.error[k]);
      else
        ImGui::TextDisabled("-");
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("* moved; error: target to its vertex, rig units");
}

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
  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) {
    ViewState& v = *ui.view;
    bool changed = false;
    int mode = static_cast<int>(v.mode);
    changed |= ImGui::RadioButton("BP", &mode, 0);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("baseline", &mode, 1);
    ImGui::SameLine();
    changed |= ImGui::RadioButton("compare", &mode, 2);
    v.mode = static_cast<ViewMode>(mode);
    int kind = static_cast<int>(v.coloring.kind);
    const char* kinds[] = {"pose sets", "weight of a pose", "fit error", "label changes", "plain"};
    ImGui::SetNextItemWidth(-60);
    if (ImGui::Combo("colour", &kind, kinds, 5)) {
      v.coloring.kind = static_cast<ColoringKind>(kind);
      if (v.coloring.kind == ColoringKind::Weight && v.coloring.pose.empty() && !m.poseNames.empty())
        v.coloring.pose = m.poseNames.front();
      changed = true;
    }
    if (v.coloring.kind == ColoringKind::Weight) {
      ImGui::SetNextItemWidth(-60);
      if (ImGui::BeginCombo("pose", v.coloring.pose.c_str())) {
        for (size_t k = 0; k < m.poseNames.size(); ++k)
          if (ImGui::Selectable(m.poseNames[k].c_str(), m.poseNames[k] == v.coloring.pose)) {
            v.coloring.pose = m.poseNames[k];
            v.selectedPose = static_cast<int>(k);
            changed = true;
          }
        ImGui::EndCombo();
      }
    }
    if (v.coloring.kind == ColoringKind::Error || v.layers.errors) {
      float scale = static_cast<float>(v.errorScale);
      ImGui::SetNextItemWidth(-60);
      if (ImGui::SliderFloat("err. scale", &scale, 1e-3f, 10.0f, "%.3g", ImGuiSliderFlags_Logarithmic)) {
        v.errorScale = scale;
        changed = true;
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("errors of this size (rig units) show in the hottest colour");
    }
    changed |= ImGui::Checkbox("face", &v.layers.mesh);
    ImGui::SameLine();
    changed |= ImGui::Checkbox("wire", &v.layers.wireframe);
    ImGui::SameLine();
    changed |= ImGui::Checkbox("shading", &v.layers.lit);
    changed |= ImGui::Checkbox("targets", &v.layers.targets);
    ImGui::SameLine();
    changed |= ImGui::Checkbox("fit", &v.layers.reconstructed);
    ImGui::SameLine();
    changed |= ImGui::Checkbox("errors", &v.layers.errors);
    if (ImGui::Button("Front")) ui.actions->cameraPreset(false);
    ImGui::SameLine();
    if (ImGui::Button("Side")) ui.actions->cameraPreset(true);
    ImGui::SameLine();
    if (ImGui::Button("Frame face")) ui.actions->frameFace();
    if (changed) ui.actions->viewChanged();
  }
  mapPanel(ui);
  if (ImGui::CollapsingHeader("Inspector", ImGuiTreeNodeFlags_DefaultOpen)) {
    const InspectorModel& in = m.inspector;
    if (!in.valid) {
      ImGui::TextDisabled("hover a vertex or marker; click to plot its curves");
    } else {
      ImGui::Text("%s  (%s view)", in.what.c_str(), in.solver.c_str());
      if (in.feature >= 0) {
        ImGui::Text("feature %d, marker %s", in.feature, in.marker.c_str());
        ImGui::Text("pose set: neutral + %s + %s", in.poseA.c_str(), in.poseB.c_str());
        ImGui::Text("weights: %.2f / %.2f / %.2f", in.w0, in.wa, in.wb);
        if (in.error >= 0)
          ImGui::Text("marker error %.3g", in.error);
        else
          ImGui::TextDisabled("marker missing this frame");
        if (ImGui::BeginTable("alts", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
          ImGui::TableSetupColumn("pose set", ImGuiTableColumnFlags_WidthStretch);
          ImGui::TableSetupColumn("data", ImGuiTableColumnFlags_WidthFixed, 52.0f);
          ImGui::TableSetupColumn("local", ImGuiTableColumnFlags_WidthFixed, 52.0f);
          ImGui::TableHeadersRow();
          for (const auto& a : in.alternatives) {
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            if (a.chosen)
              ImGui::TextColored(ImVec4(1, 0.85f, 0.4f, 1), "%s + %s *", a.poseA.c_str(), a.poseB.c_str());
            else
              ImGui::Text("%s + %s", a.poseA.c_str(), a.poseB.c_str());
            ImGui::TableSetColumnIndex(1);
            ImGui::Text("%.3g", a.dataCost);
            ImGui::TableSetColumnIndex(2);
            ImGui::Text("%.3g", a.localCost);
          }
          ImGui::EndTable();
        }
        ImGui::TextDisabled("data = R_i(t); local adds k_t and k_s terms (* chosen)");
      }
    }
  }
  if (!m.glInfo.empty()) {
    ImGui::Separator();
    ImGui::TextWrapped("%s", m.rigInfo.c_str());
    ImGui::TextDisabled("%s", m.glInfo.c_str());
  }
}

void timelinePanel(StudioUi& ui) {
  const StudioModel& m = *ui.model;
  const TimelineModel& tl = m.timeline;
  PlaybackState& pb = *ui.playback;
  Actions& a = *ui.actions;
  const int n = std::max(1, tl.numFrames);
  if (ImGui::Button("|<")) a.setFrame(0);
  ImGui::SameLine();
  if (ImGui::ArrowButton("##back", ImGuiDir_Left)) a.step(-1);
  ImGui::SameLine();
  if (ImGui::Button(pb.playing ? "Pause" : "Play ", ImVec2(52, 0))) a.togglePlay();
  ImGui::SameLine();
  if (ImGui::ArrowButton("##fwd", ImGuiDir_Right)) a.step(1);
  ImGui::SameLine();
  if (ImGui::Button(">|")) a.setFrame(n - 1);
  ImGui::SameLine();
  ImGui::Checkbox("loop", &pb.loop);
  ImGui::SameLine();
  if (ImGui::Button("next pop")) a.jumpToNextPop();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("jump to the next frame where many features change pose set (N)");
  ImGui::SameLine();
  int frame = pb.frame;
  ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x - 190));
  if (ImGui::SliderInt("##frame", &frame, 0, n - 1, "frame %d")) a.setFrame(frame);
  ImGui::SameLine();
  const int fileFrame = pb.frame < static_cast<int>(tl.frameNumbers.size()) ? tl.frameNumbers[pb.frame] : pb.frame;
  ImGui::Text("#%d  %.2f s / %.2f s", fileFrame, pb.frame / std::max(1.0, tl.fps), n / std::max(1.0, tl.fps));

  int scrub = pb.frame;
  if (timelineStrip(tl, pb.frame, 16.0f, scrub) && scrub != pb.frame) a.setFrame(scrub);
  std::string progress = tl.progressText;
  if (tl.solving && tl.etaSeconds >= 0) progress += ", about " + duration(tl.etaSeconds) + " left";
  ImGui::ProgressBar(tl.solving ? static_cast<float>(tl.progress) : 1.0f, ImVec2(-1, 0), progress.c_str());
  const float plotH = std::max(24.0f, (ImGui::GetContentRegionAvail().y - 8) / 3.0f);
  const std::vector<Rgb> energyColor{{0.55f, 0.75f, 1.0f}}, flipColor{{1.0f, 0.55f, 0.25f}},
      errColor{{0.9f, 0.35f, 0.5f}};
  if (plotFrames("##energy", {&tl.energy}, energyColor, tl.numFrames, pb.frame, plotH, "energy", scrub))
    a.setFrame(scrub);
  if (plotFrames("##flips", {&tl.flips}, flipColor, tl.numFrames, pb.frame, plotH, "flips (pose-set changes)", scrub))
    a.setFrame(scrub);
  if (plotFrames("##error", {&tl.error}, errColor, tl.numFrames, pb.frame, plotH, "marker RMS", scrub))
    a.setFrame(scrub);
}

void curvesPanel(StudioUi& ui) {
  const StudioModel& m = *ui.model;
  const CurvesModel& c = m.curves;
  ViewState& v = *ui.view;
  ImGui::TextUnformatted(c.title.c_str());
  const char* current = v.selectedPose >= 0 && v.selectedPose < static_cast<int>(m.poseNames.size())
                            ? m.poseNames[v.selectedPose].c_str()
                            : "largest poses";
  ImGui::SetNextItemWidth(160);
  if (ImGui::BeginCombo("##pose", current)) {
    if (ImGui::Selectable("largest poses", v.selectedPose < 0))
      v.selectedPose = -1, v.selectedFeature = -1, ui.actions->viewChanged();
    for (size_t k = 0; k < m.poseNames.size(); ++k)
      if (ImGui::Selectable(m.poseNames[k].c_str(), v.selectedPose == static_cast<int>(k))) {
        v.selectedPose = static_cast<int>(k);
        v.selectedFeature = -1;
        ui.actions->viewChanged();
      }
    ImGui::EndCombo();
  }
  if (v.selectedFeature >= 0) {
    ImGui::SameLine();
    if (ImGui::Button("clear feature")) v.selectedFeature = -1, ui.actions->viewChanged();
  }
  for (size_t k = 0; k < c.names.size(); ++k) {
    if (k) ImGui::SameLine();
    ImGui::TextColored(rgbVec(c.colors[k % c.colors.size()]), "%s", c.names[k].c_str());
  }
  std::vector<const std::vector<float>*> series;
  for (const auto& s : c.series) series.push_back(&s);
  int scrub = ui.playback->frame;
  const float h = std::max(30.0f, ImGui::GetContentRegionAvail().y - 4);
  if (!series.empty() &&
      plotFrames("##curves", series, c.colors, m.timeline.numFrames, ui.playback->frame, h, "weight 0..1", scrub, true))
    ui.actions->setFrame(scrub);
}

void modals(StudioUi& ui) {
  const StudioModel& m = *ui.model;
  if (!m.errorMessage.empty() && !ImGui::IsPopupOpen("Message")) ImGui::OpenPopup("Message");
  ImGui::SetNextWindowSize(ImVec2(560, 0), ImGuiCond_Appearing);
  if (ImGui::BeginPopupModal("Message", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(540);
    ImGui::TextUnformatted(m.errorMessage.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::Button("OK", ImVec2(120, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter))) {
      ui.actions->dismissError();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (m.quitPrompt && !ImGui::IsPopupOpen("Unsaved changes")) ImGui::OpenPopup("Unsaved changes");
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    if (m.mapEditor.unsaved)
      ImGui::Text("The marker map has unsaved corrections (%d marker%s moved).", m.mapEditor.edited,
                  m.mapEditor.edited == 1 ? "" : "s");
    if (m.unsaved) ImGui::TextUnformatted("The session has unsaved changes.");
    ImGui::TextUnformatted("Save before quitting?");
    if (ImGui::Button("Save and quit")) {
      if (m.mapEditor.unsaved) {
        openBrowser(*ui.browser, BrowsePurpose::SaveMap, m.mapEditor.mapPath);
        ui.browser->quitAfterSave = true;
        ui.actions->answerQuit(false, false);
      } else if (m.sessionPath.empty()) {
        openBrowser(*ui.browser, BrowsePurpose::SaveSession, "");
        ui.browser->quitAfterSave = true;
        ui.actions->answerQuit(false, false);
      } else {
        ui.actions->answerQuit(true, true);
      }
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Quit without saving")) {
      ui.actions->answerQuit(false, true);
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) {
      ui.actions->answerQuit(false, false);
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (ui.view->showHelp) {
    ImGui::SetNextWindowSize(ImVec2(520, 0), ImGuiCond_Appearing);
    if (ImGui::Begin("Keyboard and mouse", &ui.view->showHelp, ImGuiWindowFlags_AlwaysAutoResize))
      ImGui::TextUnformatted(keyboardHelp());
    ImGui::End();
  }
}

void handleKeys(StudioUi& ui) {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  Actions& a = *ui.actions;
  auto pressed = [](int key, bool repeat = false) { return ImGui::IsKeyPressed(key, repeat); };
  auto named = [](ImGuiKey k) { return ImGui::GetKeyIndex(k); };
  if (io.KeyCtrl) {
    if (pressed('Z')) a.undoMapEdit();
    if (pressed('S')) {
      if (ui.model->sessionPath.empty())
        openBrowser(*ui.browser, BrowsePurpose::SaveSession, "");
      else
        a.saveSession("");
    }
    if (pressed('O')) openBrowser(*ui.browser, BrowsePurpose::OpenSession, "");
    if (pressed('Q')) a.requestQuit();
    return;
  }
  if (pressed(named(ImGuiKey_Space))) a.togglePlay();
  if (pressed(named(ImGuiKey_LeftArrow), true)) a.step(-1);
  if (pressed(named(ImGuiKey_RightArrow), true)) a.step(1);
  if (pressed(named(ImGuiKey_Home))) a.setFrame(0);
  if (pressed(named(ImGuiKey_End))) a.setFrame(ui.model->timeline.numFrames - 1);
  if (pressed('B')) a.toggleBaseline();
  if (pressed('C')) {
    ui.view->mode = ui.view->mode == ViewMode::Compare ? ViewMode::Bp : ViewMode::Compare;
    a.viewChanged();
  }
  if (pressed('F')) a.frameFace();
  if (pressed('N')) a.jumpToNextPop();
  if (pressed('W')) ui.view->layers.wireframe = !ui.view->layers.wireframe, a.viewChanged();
  if (pressed('P')) ui.view->coloring.kind = ColoringKind::PoseSet, a.viewChanged();
  if (pressed('E')) ui.view->coloring.kind = ColoringKind::Error, a.viewChanged();
  if (pressed('H')) ui.view->showHelp = !ui.view->showHelp;
  MapEditState& me = ui.view->mapEdit;
  if (pressed('M')) {
    me.active = !me.active;
    if (!me.active) me.pickingVertex = false;
    a.viewChanged();
  }
  if (pressed(named(ImGuiKey_Escape)) && me.active) {
    if (me.pickingVertex)
      me.pickingVertex = false;
    else
      a.selectMapMarker(-1);
  }
  if (pressed('1')) a.cameraPreset(false);
  if (pressed('3')) a.cameraPreset(true);
  render::OrbitCamera& cam = *ui.camera;
  const float step = 12.0f;
  bool moved = false;
  if (io.KeyShift) {
    if (pressed('J', true)) cam.pan(-step, 0, 400), moved = true;
    if (pressed('L', true)) cam.pan(step, 0, 400), moved = true;
    if (pressed('I', true)) cam.pan(0, -step, 400), moved = true;
    if (pressed('K', true)) cam.pan(0, step, 400), moved = true;
  } else {
    if (pressed('J', true)) cam.orbit(-step, 0), moved = true;
    if (pressed('L', true)) cam.orbit(step, 0), moved = true;
    if (pressed('I', true)) cam.orbit(0, step), moved = true;
    if (pressed('K', true)) cam.orbit(0, -step), moved = true;
  }
  if (pressed('=', true)) cam.zoom(1), moved = true;
  if (pressed('-', true)) cam.zoom(-1), moved = true;
  if (moved) a.viewChanged();
}

void handleViewportMouse(StudioUi& ui, const std::vector<render::ViewRect>& rects) {
  ImGuiIO& io = ImGui::GetIO();
  static bool dragging = false;
  static ImVec2 pressPos;
  static int dragButton = -1;
  int over = -1;
  for (size_t i = 0; i < rects.size(); ++i) {
    const auto& r = rects[i];
    if (io.MousePos.x >= r.x && io.MousePos.x < r.x + r.width && io.MousePos.y >= r.y && io.MousePos.y < r.y + r.height)
      over = static_cast<int>(i);
  }
  const bool free = !io.WantCaptureMouse || dragging;
  if (over >= 0 && free)
    ui.actions->hover(over, io.MousePos.x - rects[over].x, io.MousePos.y - rects[over].y);
  else
    ui.actions->hover(-1, 0, 0);
  if (!free && !dragging) return;
  render::OrbitCamera& cam = *ui.camera;
  if (!dragging && over >= 0) {
    for (int b = 0; b < 3; ++b)
      if (ImGui::IsMouseClicked(b)) {
        dragging = true;
        dragButton = b;
        pressPos = io.MousePos;
      }
    if (io.MouseWheel != 0.0f) {
      cam.zoom(io.MouseWheel);
      ui.actions->viewChanged();
    }
  }
  if (dragging) {
    const ImVec2 d = io.MouseDelta;
    const int h = over >= 0 ? rects[over].height : (rects.empty() ? 400 : rects[0].height);
    if (d.x != 0 || d.y != 0) {
      if (dragButton == 0 && !io.KeyShift)
        cam.orbit(d.x, d.y);
      else
        cam.pan(d.x, d.y, h);
    }
    if (!ImGui::IsMouseDown(dragButton)) {
      const float moved = std::fabs(io.MousePos.x - pressPos.x) + std::fabs(io.MousePos.y - pressPos.y);
      if (moved < 3.0f && dragButton == 0 && ui.view->mapEdit.active && over >= 0) {
        ui.actions->mapClick(over, io.MousePos.x - rects[over].x, io.MousePos.y - rects[over].y);
      } else if (moved < 3.0f && dragButton == 0 && ui.model->inspector.valid && ui.model->inspector.feature >= 0) {
        ui.view->selectedFeature = ui.model->inspector.feature;
        ui.view->selectedPose = -1;
      }
      dragging = false;
      ui.actions->viewChanged();
    }
  }
}

/// Marker names over the viewports (map mode), on the background draw list so panels stay on top.
void mapLabels(const StudioModel& m, const std::vector<render::ViewRect>& rects) {
  if (m.mapEditor.labels.empty()) return;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  for (const ScreenLabel& l : m.mapEditor.labels) {
    if (l.view < 0 || l.view >= static_cast<int>(rects.size())) continue;
    const render::ViewRect& r = rects[l.view];
    const ImVec2 p(r.x + l.x + 7.0f, r.y + l.y - 7.0f);
    const ImVec2 size = ImGui::CalcTextSize(l.text.c_str());
    dl->PushClipRect(ImVec2(r.x, r.y), ImVec2(r.x + r.width, r.y + r.height), true);
    dl->AddRectFilled(ImVec2(p.x - 2, p.y - 1), ImVec2(p.x + size.x + 2, p.y + size.y + 1),
                      l.highlight ? IM_COL32(90, 70, 0, 220) : IM_COL32(0, 0, 0, 150), 2.0f);
    dl->AddText(p, l.highlight ? IM_COL32(255, 220, 40, 255) : IM_COL32(235, 235, 235, 255), l.text.c_str());
    dl->PopClipRect();
  }
}

void dispatchBrowser(StudioUi& ui) {
  std::string chosen;
  BrowsePurpose purpose = BrowsePurpose::None;
  if (!drawFileBrowser(*ui.browser, ui.model->recentFiles, chosen, purpose)) return;
  Actions& a = *ui.actions;
  switch (purpose) {
    case BrowsePurpose::OpenRig:
      a.open(FileKind::Rig, chosen);
      break;
    case BrowsePurpose::OpenTake:
      a.open(FileKind::Take, chosen);
      break;
    case BrowsePurpose::OpenMap:
      a.open(FileKind::Map, chosen);
      break;
    case BrowsePurpose::OpenTruth:
      a.open(FileKind::Truth, chosen);
      break;
    case BrowsePurpose::OpenSession:
      a.open(FileKind::Session, chosen);
      break;
    case BrowsePurpose::SaveSession:
      a.saveSession(chosen);
      if (ui.browser->quitAfterSave && !ui.model->unsaved) a.answerQuit(false, true);
      ui.browser->quitAfterSave = false;
      break;
    case BrowsePurpose::ExportBp:
      a.exportResult(core::SolverKind::Bp, chosen);
      break;
    case BrowsePurpose::ExportBaseline:
      a.exportResult(core::SolverKind::Independent, chosen);
      break;
    case BrowsePurpose::ExportPng:
      a.exportPng(chosen);
      break;
    case BrowsePurpose::SaveMap:
      a.saveMap(chosen);
      if (ui.browser->quitAfterSave && !ui.model->mapEditor.unsaved) {
        // Quitting: the map is saved; now the session, if it has changes.
        if (!ui.model->unsaved) {
          a.answerQuit(false, true);
        } else if (ui.model->sessionPath.empty()) {
          openBrowser(*ui.browser, BrowsePurpose::SaveSession, "");
          ui.browser->quitAfterSave = true;
          return;
        } else {
          a.answerQuit(true, true);
        }
      }
      ui.browser->quitAfterSave = false;
      break;
    case BrowsePurpose::None:
      break;
  }
}

}  // namespace

const char* keyboardHelp() {
  return "Space        play / pause (at the take's frame rate, dropping frames rather than lagging)\n"
         "Left, Right  step one frame          Home, End  first / last frame\n"
         "N            jump to the next label pop\n"
         "B            baseline / BP            C  compare side by side\n"
         "F            frame the face           1, 3  front / side view\n"
         "P, E         pose-set / error colouring   W  wireframe\n"
         "M            marker map mode: click a marker, then the face where it belongs; Esc cancels\n"
         "Ctrl+Z       undo the last marker map correction\n"
         "J L I K      orbit    Shift+J L I K  pan    = -  zoom\n"
         "Ctrl+S       save the session      Ctrl+O  open a session     Ctrl+Q  quit\n"
         "H            this help\n\n"
         "Mouse: left-drag orbits, right- or middle-drag (or Shift+left) pans, the wheel zooms;\n"
         "hover a vertex or marker to inspect it, click to plot its feature's weight curves.\n"
         "Parameters: drag the k_s / k_t sliders (logarithmic) or type a value and press Enter.";
}

std::vector<render::ViewRect> drawStudioUi(StudioUi& ui, int width, int height, const LayoutOptions& layout) {
  const StudioModel& m = *ui.model;
  menuBar(ui);
  const float top = ImGui::GetFrameHeight();
  const float left = std::min(layout.leftWidth, width * 0.3f);
  const float right = std::min(layout.rightWidth, width * 0.25f);
  const float bottom = std::min(layout.bottomHeight, height * 0.35f);
  const float midH = height - top - bottom;
  const ImGuiWindowFlags panel = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;

  ImGui::SetNextWindowPos(ImVec2(0, top));
  ImGui::SetNextWindowSize(ImVec2(left, midH));
  if (ImGui::Begin("Studio", nullptr, panel | ImGuiWindowFlags_NoTitleBar)) parametersPanel(ui);
  ImGui::End();

  ImGui::SetNextWindowPos(ImVec2(width - right, top));
  ImGui::SetNextWindowSize(ImVec2(right, midH));
  if (ImGui::Begin("Pose sets", nullptr, panel)) {
    colorBarWidget(m.colorBar, right - 24);
    if (m.colorBar.visible) ImGui::Separator();
    const bool two = ui.view->mode == ViewMode::Compare;
    const float avail = ImGui::GetContentRegionAvail().y;
    const float header = 2.0f * ImGui::GetTextLineHeightWithSpacing();
    const float h = two ? avail * 0.5f - header - 6 : avail - header - 4;
    if (ui.view->mode != ViewMode::Independent) legendTable(m.bp, h);
    if (ui.view->mode != ViewMode::Bp) legendTable(m.independent, h);
  }
  ImGui::End();

  const float timelineW = std::floor(width * 0.6f);
  ImGui::SetNextWindowPos(ImVec2(0, top + midH));
  ImGui::SetNextWindowSize(ImVec2(timelineW, bottom));
  if (ImGui::Begin("Timeline", nullptr, panel)) timelinePanel(ui);
  ImGui::End();
  ImGui::SetNextWindowPos(ImVec2(timelineW, top + midH));
  ImGui::SetNextWindowSize(ImVec2(width - timelineW, bottom));
  if (ImGui::Begin("Curves", nullptr, panel)) curvesPanel(ui);
  ImGui::End();

  // Viewports fill the middle.
  std::vector<render::ViewRect> rects;
  const int vx = static_cast<int>(left), vy = static_cast<int>(top);
  const int vw = static_cast<int>(width - left - right), vh = static_cast<int>(midH);
  if (ui.numViews == 2) {
    const int half = vw / 2;
    rects.push_back({vx, vy, half - 1, vh});
    rects.push_back({vx + half + 1, vy, vw - half - 1, vh});
  } else {
    rects.push_back({vx, vy, vw, vh});
  }
  if (ui.view->showMetrics && m.hasDocument) {
    if (ui.view->mode == ViewMode::Compare) {
      metricsOverlay(0, rects[0], m.bp, true);
      metricsOverlay(1, rects[1], m.independent, true);
    } else {
      metricsOverlay(0, rects[0], ui.view->mode == ViewMode::Independent ? m.independent : m.bp, false);
    }
  }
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
  mapLabels(m, rects);
  dispatchBrowser(ui);
  modals(ui);
  if (ui.interactive) {
    handleKeys(ui);
    handleViewportMouse(ui, rects);
  }
  return rects;
}

}  // namespace blendmap::ui
