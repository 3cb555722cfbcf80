#pragma once
// An in-app file browser (no native dialog library is packaged on Debian for this): a window listing a folder,
// with a path field, an extension filter, folder navigation and the recent files. It edits FileBrowserState and
// reports a chosen path; what the path is for (`purpose`) is the caller's business.

#include <string>
#include <vector>

namespace blendmap::ui {

enum class BrowsePurpose {
  None,
  OpenRig,
  OpenTake,
  OpenMap,
  OpenTruth,
  OpenSession,
  SaveSession,
  ExportBp,
  ExportBaseline,
  ExportPng,
  SaveMap
};

struct FileBrowserState {
  BrowsePurpose purpose = BrowsePurpose::None;  ///< None: closed
  std::string folder;                           ///< folder being listed (absolute)
  std::string name;                             ///< file name typed or clicked
  bool pickFolder = false;                      ///< choosing a folder (rigs, export targets) rather than a file
  bool save = false;                            ///< the name may be a new file
  std::vector<std::string> extensions;          ///< shown files end with one of these (empty: all)
  bool quitAfterSave = false;                   ///< the quit prompt opened it: quit once the session is saved
  // Listing cache.
  std::string listedFolder;
  std::vector<std::string> folders, files;
  std::string error;
};

/// Opens the browser for a purpose (sets title, filters, folder/file mode). `start` is the folder to show first.
void openBrowser(FileBrowserState& s, BrowsePurpose purpose, const std::string& start);
/// Title of the browser window for a purpose.
std::string browserTitle(BrowsePurpose p);
/// Re-reads the folder when it changed; lists sub-folders and matching files, sorted. No ImGui.
void refreshListing(FileBrowserState& s);
/// Draws the browser when open. Returns true when the user chose a path (written to `chosen`, with the purpose it
/// was opened for); the browser then closes.
bool drawFileBrowser(FileBrowserState& s, const std::vector<std::string>& recent, std::string& chosen,
                     BrowsePurpose& purpose);

}  // namespace blendmap::ui
