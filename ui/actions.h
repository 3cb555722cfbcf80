#pragma once
// What the panels ask the app to do. The app's logic (app/studio/studio_app.h) implements it; the panels call it
// when a widget reports a change, after editing the plain state (ui_state.h) where that state is the panel's own.

#include <string>

#include "core/retarget/retargeter.h"

namespace blendmap::ui {

enum class FileKind { Rig, Take, Map, Truth, Session };

class Actions {
 public:
  virtual ~Actions() = default;
  // Files.
  virtual void open(FileKind kind, const std::string& path) = 0;
  virtual void openDemo() = 0;
  /// Saves the session to `path` (empty: to the current session file).
  virtual void saveSession(const std::string& path) = 0;
  virtual void exportResult(core::SolverKind solver, const std::string& folder) = 0;
  virtual void exportPng(const std::string& path) = 0;
  // Solving.
  /// New k_s, k_t, iteration cap, damping or solver: re-solves the visible frame now, then the take behind.
  virtual void setParams(const core::SolveParams& params) = 0;
  // Time.
  virtual void setFrame(int frame) = 0;
  virtual void togglePlay() = 0;
  virtual void step(int delta) = 0;
  virtual void jumpToNextPop() = 0;
  // View.
  /// The ViewState or the camera was edited in place.
  virtual void viewChanged() = 0;
  virtual void toggleBaseline() = 0;
  virtual void frameFace() = 0;
  virtual void cameraPreset(bool side) = 0;
  /// The mouse is over pixel (x, y) of viewport `view` (0 left, 1 right) or over none (view = -1).
  virtual void hover(int view, float x, float y) = 0;
  // Marker map (ViewState::mapEdit).
  /// A click (not a drag) in viewport `view` at pixel (x, y) while the map mode is on: selects the marker under it,
  /// or, when a marker is selected and waiting for a vertex, re-maps it to the face vertex under the click.
  virtual void mapClick(int view, float x, float y) = 0;
  /// Selects a marker from the list (-1: none); the next face click re-maps it.
  virtual void selectMapMarker(int marker) = 0;
  /// Re-maps take marker `marker` to rig vertex `vertex` and rebuilds the problem off the UI thread.
  virtual void remapMarker(int marker, int vertex) = 0;
  /// Reverts the last re-mapping.
  virtual void undoMapEdit() = 0;
  /// Writes the map in force to `path` (marker,vertex CSV, atomically) and uses it as the document's map file.
  virtual void saveMap(const std::string& path) = 0;
  // App.
  virtual void requestQuit() = 0;
  /// Answer to the quit prompt: save first, quit without saving, or go back (cancel).
  virtual void answerQuit(bool save, bool quit) = 0;
  virtual void dismissError() = 0;
};

}  // namespace blendmap::ui
