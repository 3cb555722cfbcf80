// The modal windows and the file browser's outcome: the message box (errors, until dismissed), the "unsaved
// changes" prompt on quit (save the map, then the session, then quit), the keyboard help, and what a path chosen in
// the file browser is for (open, save, export, through Actions).

#include <imgui.h>
#include <imgui_internal.h>  // BringWindowToDisplayFront

#include "ui/panels.h"

namespace blendmap::ui {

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
    // Opaque and above every other window (the metrics strips, the panels): help that is read through is unread.
    ImGui::SetNextWindowSize(ImVec2(520, 0), ImGuiCond_Appearing);
    ImGui::SetNextWindowBgAlpha(1.0f);
    if (ImGui::Begin("Keyboard and mouse", &ui.view->showHelp, ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::BringWindowToDisplayFront(ImGui::GetCurrentWindow());
      ImGui::TextUnformatted(keyboardHelp());
    }
    ImGui::End();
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

}  // namespace blendmap::ui
