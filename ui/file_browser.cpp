#include "ui/file_browser.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <filesystem>

namespace blendmap::ui {

namespace fs = std::filesystem;

std::string browserTitle(BrowsePurpose p) {
  switch (p) {
    case BrowsePurpose::OpenRig:
      return "Open rig (a folder of OBJs or a rig.json)";
    case BrowsePurpose::OpenTake:
      return "Open take";
    case BrowsePurpose::OpenMap:
      return "Open marker map";
    case BrowsePurpose::OpenTruth:
      return "Open truth cache (PC2)";
    case BrowsePurpose::OpenSession:
      return "Open session";
    case BrowsePurpose::SaveSession:
      return "Save session as";
    case BrowsePurpose::ExportBp:
      return "Export BP result into folder";
    case BrowsePurpose::ExportBaseline:
      return "Export baseline result into folder";
    case BrowsePurpose::ExportPng:
      return "Export viewport PNG";
    case BrowsePurpose::SaveMap:
      return "Save marker map as (marker,vertex CSV)";
    case BrowsePurpose::None:
      break;
  }
  return "Browse";
}

void openBrowser(FileBrowserState& s, BrowsePurpose purpose, const std::string& start) {
  s.purpose = purpose;
  s.name.clear();
  s.error.clear();
  s.listedFolder.clear();
  s.pickFolder = purpose == BrowsePurpose::OpenRig || purpose == BrowsePurpose::ExportBp ||
                 purpose == BrowsePurpose::ExportBaseline;
  s.save = purpose == BrowsePurpose::SaveSession || purpose == BrowsePurpose::ExportPng ||
           purpose == BrowsePurpose::SaveMap || purpose == BrowsePurpose::ExportBp ||
           purpose == BrowsePurpose::ExportBaseline;
  switch (purpose) {
    case BrowsePurpose::OpenRig:
      s.extensions = {".json"};
      break;
    case BrowsePurpose::OpenTake:
      s.extensions = {".csv", ".trc", ".c3d", ".ma"};
      break;
    case BrowsePurpose::OpenMap:
    case BrowsePurpose::SaveMap:
      s.extensions = {".csv"};
      break;
    case BrowsePurpose::OpenTruth:
      s.extensions = {".pc2"};
      break;
    case BrowsePurpose::OpenSession:
    case BrowsePurpose::SaveSession:
      s.extensions = {".json"};
      break;
    case BrowsePurpose::ExportPng:
      s.extensions = {".png"};
      break;
    default:
      s.extensions.clear();
      break;
  }
  if (purpose == BrowsePurpose::SaveSession) s.name = "session.blendmap.json";
  if (purpose == BrowsePurpose::ExportPng) s.name = "viewport.png";
  std::error_code ec;
  fs::path folder = start.empty() ? fs::current_path(ec) : fs::path(start);
  if (purpose == BrowsePurpose::SaveMap) {
    // Start beside the map in force, suggesting a new name so the original stays as it was.
    const fs::path stem = fs::is_directory(folder, ec) || start.empty() ? fs::path("marker_map") : folder.stem();
    s.name = stem.string() + "_edited.csv";
  }
  if (!fs::is_directory(folder, ec)) folder = folder.parent_path();
  if (!fs::is_directory(folder, ec)) folder = fs::current_path(ec);
  s.folder = fs::absolute(folder, ec).lexically_normal().string();
}

void refreshListing(FileBrowserState& s) {
  if (s.listedFolder == s.folder) return;
  s.listedFolder = s.folder;
  s.folders.clear();
  s.files.clear();
  s.error.clear();
  std::error_code ec;
  fs::directory_iterator it(s.folder, fs::directory_options::skip_permission_denied, ec), end;
  if (ec) {
    s.error = s.folder + ": " + ec.message();
    return;
  }
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code e2;
    if (it->is_directory(e2)) {
      s.folders.push_back(name);
    } else {
      std::string ext = it->path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
      if (s.extensions.empty() || std::find(s.extensions.begin(), s.extensions.end(), ext) != s.extensions.end())
        s.files.push_back(name);
    }
  }
  std::sort(s.folders.begin(), s.folders.end());
  std::sort(s.files.begin(), s.files.end());
}

bool drawFileBrowser(FileBrowserState& s, const std::vector<std::string>& recent, std::string& chosen,
                     BrowsePurpose& purpose) {
  if (s.purpose == BrowsePurpose::None) return false;
  purpose = s.purpose;
  refreshListing(s);
  bool done = false;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x * 0.5f, vp->WorkPos.y + vp->WorkSize.y * 0.5f),
                          ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(640, 460), ImGuiCond_Appearing);
  ImGui::SetNextWindowBgAlpha(1.0f);  // opaque: the face behind it would make the listing hard to read
  bool open = true;
  const std::string title = browserTitle(s.purpose) + "###filebrowser";
  if (ImGui::Begin(title.c_str(), &open, ImGuiWindowFlags_NoCollapse)) {
    ImGui::SetNextItemWidth(-80);
    std::string folder = s.folder;
    if (ImGui::InputText("##folder", &folder, ImGuiInputTextFlags_EnterReturnsTrue)) {
      std::error_code ec;
      if (fs::is_directory(folder, ec))
        s.folder = fs::absolute(folder, ec).lexically_normal().string();
      else if (fs::exists(folder, ec)) {
        s.folder = fs::absolute(folder, ec).parent_path().string();
        s.name = fs::path(folder).filename().string();
      } else
        s.error = folder + ": no such folder";
    }
    ImGui::SameLine();
    if (ImGui::Button("Up")) s.folder = fs::path(s.folder).parent_path().string();
    if (!s.extensions.empty()) {
      std::string exts;
      for (const auto& e : s.extensions) exts += (exts.empty() ? "" : " ") + e;
      ImGui::TextDisabled("showing folders and %s files", exts.c_str());
    }
    const float footer = ImGui::GetFrameHeightWithSpacing() * 2 + (recent.empty() ? 0 : 110);
    ImGui::BeginChild("listing", ImVec2(0, -footer), true);
    for (const auto& d : s.folders) {
      const std::string label = "[" + d + "]";
      if (ImGui::Selectable(label.c_str(), s.pickFolder && s.name == d, ImGuiSelectableFlags_AllowDoubleClick)) {
        if (ImGui::IsMouseDoubleClicked(0) || !s.pickFolder)
          s.folder = (fs::path(s.folder) / d).string();
        else
          s.name = d;
      }
    }
    for (const auto& f : s.files) {
      if (ImGui::Selectable(f.c_str(), s.name == f, ImGuiSelectableFlags_AllowDoubleClick)) {
        s.name = f;
        if (ImGui::IsMouseDoubleClicked(0)) {
          chosen = (fs::path(s.folder) / f).string();
          done = true;
        }
      }
    }
    ImGui::EndChild();
    if (!recent.empty()) {
      ImGui::TextDisabled("recent");
      ImGui::BeginChild("recent", ImVec2(0, 90), true);
      for (const auto& r : recent)
        if (ImGui::Selectable(r.c_str())) {
          std::error_code ec;
          if (fs::is_directory(r, ec) && !s.pickFolder)
            s.folder = r;
          else {
            s.folder = fs::path(r).parent_path().string();
            s.name = fs::path(r).filename().string();
          }
        }
      ImGui::EndChild();
    }
    ImGui::SetNextItemWidth(-200);
    ImGui::InputText(s.pickFolder ? "folder name" : "file name", &s.name);
    ImGui::SameLine();
    const char* okLabel = s.pickFolder ? (s.save ? "Export here" : "Use folder") : (s.save ? "Save" : "Open");
    if (ImGui::Button(okLabel)) {
      const fs::path p = s.name.empty() ? fs::path(s.folder) : fs::path(s.folder) / s.name;
      std::error_code ec;
      if (!s.save && !fs::exists(p, ec))
        s.error = p.string() + " does not exist";
      else if (!s.pickFolder && !s.save && fs::is_directory(p, ec) && s.purpose != BrowsePurpose::OpenRig)
        s.folder = p.string();
      else {
        chosen = p.string();
        done = true;
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) open = false;
    if (!s.error.empty()) ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "%s", s.error.c_str());
  }
  ImGui::End();
  if (!open) s.purpose = BrowsePurpose::None;
  if (done) s.purpose = BrowsePurpose::None;
  return done;
}

}  // namespace blendmap::ui
