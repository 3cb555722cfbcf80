#include "ui/input.h"

#include <imgui.h>

#include <cmath>

namespace blendmap::ui {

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

}  // namespace blendmap::ui
