// The main menu bar: File (open, recent, save, export, quit), View (mode, colouring, layers, camera), Edit (undo a
// map correction), Help; the document's name, its save state and the measured frame rate on the right. Items that
// need a file open the in-app browser (file_browser.h), whose choice dialogs.cpp hands to the app.

#include <imgui.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "ui/panels.h"
#include "ui/widgets.h"

namespace blendmap::ui {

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
      if (ImGui::MenuItem("BP result (results + .glb, Live Link CSV, Maya .anim)..."))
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

}  // namespace blendmap::ui
