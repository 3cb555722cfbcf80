#include "app/studio/studio_window.h"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "core/util/atomic_file.h"
#include "render/gl_renderer.h"
#include "ui/studio_ui.h"

namespace blendmap::studio {

namespace {
std::string glfwErrorText;
void onGlfwError(int code, const char* description) {
  glfwErrorText = std::string(description ? description : "?") + " (GLFW error " + std::to_string(code) + ")";
}

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The measurement script of --measure, a small state machine stepped once per frame.
struct Measurement {
  enum class Phase { WaitSettled, Playback, Latency, WaitIdle, Done } phase = Phase::WaitSettled;
  double phaseStart = 0.0;
  int frames = 0;
  double fps = 0.0;
  int changes = 0;
  double changeStart = 0.0;
  bool awaitingFrame = false;
  std::vector<double> visibleMs, latencyMs;
  double lastChangeTime = 0.0;
  double takeSeconds = -1.0, takeWallSeconds = -1.0;
};
}  // namespace

const char* noDisplayMessage() {
  return "blendmap-studio: no display available (set DISPLAY or run under xvfb-run -a); for batch work use the "
         "`blendmap` CLI";
}

int runStudioWindow(StudioOptions options, const WindowOptions& w) {
  const bool headless = !w.screenshot.empty() || w.measure;
  glfwSetErrorCallback(onGlfwError);
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if (!glfwInit()) {
    std::cerr << noDisplayMessage() << "\n";
    if (!glfwErrorText.empty() && ((display && *display) || (wayland && *wayland)))
      std::cerr << "  (" << glfwErrorText << ")\n";
    return kExitNoDisplay;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
#ifdef __APPLE__
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
#endif
  glfwWindowHint(GLFW_SAMPLES, 0);  // categorical colours stay exact (pixel tests count them)
  GLFWwindow* window = glfwCreateWindow(w.width, w.height, "blendmap-studio", nullptr, nullptr);
  if (!window) {
    std::cerr
        << "blendmap-studio: could not open an OpenGL 3.3 core window: " << glfwErrorText
        << "\n  (on a machine without a GPU, Mesa's llvmpipe provides one; for batch work use the `blendmap` CLI)\n";
    glfwTerminate();
    return kExitNoDisplay;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(headless ? 0 : 1);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is computed, nothing to remember
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 3.0f;
  ImGui::GetStyle().FrameRounding = 2.0f;
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int code = kExitOk;
  {
    std::unique_ptr<render::GlRenderer> renderer;
    try {
      renderer = std::make_unique<render::GlRenderer>();
    } catch (const std::exception& e) {
      std::cerr << "blendmap-studio: " << e.what() << "\n";
      code = kExitRenderFailed;
    }
    if (renderer) {
      if (headless) options.persistent = false;
      StudioApp app(std::move(options));
      app.setGlInfo(render::GlRenderer::contextDescription());
      if (headless) std::cerr << "blendmap-studio: " << render::GlRenderer::contextDescription() << "\n";
      ui::FileBrowserState browser;
      const double start = nowSeconds();
      int settledFrames = 0;
      int fpsFrames = 0;
      double fpsStart = start;
      Measurement meas;
      for (;;) {
        const bool busy = app.playback().playing || app.loading() || headless ||
                          (app.scheduler() && !app.scheduler()->idle()) || app.model().exporting;
        if (busy)
          glfwPollEvents();
        else
          glfwWaitEventsTimeout(0.1);
        if (glfwWindowShouldClose(window)) {
          glfwSetWindowShouldClose(window, GLFW_FALSE);
          app.requestQuit();
        }
        const double now = nowSeconds();
        // --measure: a k_s change lands at the start of a frame, as a slider's does during that frame's UI pass.
        if (w.measure && meas.phase == Measurement::Phase::Latency && !meas.awaitingFrame &&
            now - meas.lastChangeTime > 0.4) {
          core::SolveParams p = app.editParams();
          p.ks = meas.changes % 2 ? p.ks / 1.7 : p.ks * 1.7;
          meas.changeStart = nowSeconds();
          app.setParams(p);  // the visible frame is re-solved here, on the UI thread
          meas.visibleMs.push_back(app.model().lastVisibleSolveMs);
          meas.awaitingFrame = true;
        }
        app.update(now);
        if (headless && !app.startupError().empty()) {
          std::cerr << "blendmap-studio: " << app.startupError() << "\n";
          code = kExitLoadFailed;
          break;
        }

        int winW = 0, winH = 0, fbW = 0, fbH = 0;
        glfwGetWindowSize(window, &winW, &winH);
        glfwGetFramebufferSize(window, &fbW, &fbH);
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        ui::StudioUi ui;
        ui.model = &app.model();
        ui.view = &app.view();
        ui.playback = &app.playback();
        ui.params = &app.editParams();
        ui.camera = &app.camera();
        ui.browser = &browser;
        ui.actions = &app;
        ui.numViews = app.numViews();
        ui.interactive = !headless;
        if (headless && w.hoverX >= 0) app.hover(0, w.hoverX, w.hoverY);
        if (headless && w.showWindow == "help") app.view().showHelp = true;
        if (headless && w.showWindow == "browser" && browser.purpose == ui::BrowsePurpose::None && settledFrames == 0)
          ui::openBrowser(browser, ui::BrowsePurpose::OpenTake, "");
        std::vector<render::ViewRect> rects = ui::drawStudioUi(ui, winW, winH);
        const float sx = winW > 0 ? static_cast<float>(fbW) / winW : 1.0f,
                    sy = winH > 0 ? static_cast<float>(fbH) / winH : 1.0f;
        for (auto& r : rects) {
          r.x = static_cast<int>(r.x * sx), r.y = static_cast<int>(r.y * sy);
          r.width = static_cast<int>(r.width * sx), r.height = static_cast<int>(r.height * sy);
        }
        app.setViewRects(rects);
        std::vector<render::ViewRect> metrics = ui.metricsRects;
        for (auto& r : metrics) {
          r.x = static_cast<int>(r.x * sx), r.y = static_cast<int>(r.y * sy);
          r.width = static_cast<int>(r.width * sx), r.height = static_cast<int>(r.height * sy);
        }
        app.setOverlayRects(std::move(metrics));
        app.refreshViews();  // a panel's change this frame is drawn this frame
        ImGui::Render();
        renderer->beginFrame(fbW, fbH, Eigen::Vector3f(0.09f, 0.09f, 0.11f));
        for (int i = 0; i < app.numViews() && i < static_cast<int>(rects.size()); ++i)
          renderer->drawView(rects[i], app.camera(), app.content(i), app.style(i));
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

        // File > Export > Viewport PNG: the viewport area, read before the swap.
        if (auto png = app.takePngRequest()) {
          render::ViewRect all = rects.front();
          if (rects.size() > 1) all.width = rects.back().x + rects.back().width - all.x;
          std::vector<uint8_t> px;
          std::string err;
          if (!renderer->readPixels(all, px))
            err = "could not read the frame buffer";
          else
            render::writePng(*png, all.width, all.height, px, &err);
          app.reportPngWritten(*png, err);
        }

        if (!w.screenshot.empty()) {
          settledFrames = app.settled() ? settledFrames + 1 : 0;
          if (settledFrames >= 4) {  // a few frames so ImGui's auto-sized windows settle
            std::vector<uint8_t> px;
            std::string err;
            const render::ViewRect all{0, 0, fbW, fbH};
            if (!renderer->readPixels(all, px))
              err = "could not read the frame buffer";
            else if (render::writePng(w.screenshot, fbW, fbH, px, &err)) {
              core::Json info = app.describeViews();
              core::Json size = core::Json::array();
              size.push(fbW);
              size.push(fbH);
              info.set("size", size);
              info.set("gl", render::GlRenderer::contextDescription());
              try {
                core::writeFileAtomic(w.screenshot + ".json", info.dump() + "\n");
              } catch (const std::exception& e) {
                err = e.what();
              }
            }
            if (!err.empty()) {
              std::cerr << "blendmap-studio: " << err << "\n";
              code = kExitRenderFailed;
            } else {
              std::cerr << "blendmap-studio: wrote " << w.screenshot << " (" << fbW << "x" << fbH << ")\n";
            }
            break;
          }
        }

        if (w.measure) {
          using P = Measurement::Phase;
          switch (meas.phase) {
            case P::WaitSettled:
              if (app.settled() && app.scheduler()->idle()) {
                meas.phase = P::Playback;
                meas.phaseStart = now;
                meas.frames = 0;
                app.togglePlay();
              }
              break;
            case P::Playback:
              ++meas.frames;
              if (now - meas.phaseStart >= 4.0) {
                meas.fps = meas.frames / (now - meas.phaseStart);
                app.togglePlay();
                meas.phase = P::Latency;
                meas.changeStart = 0.0;
              }
              break;
            case P::Latency:
              if (meas.awaitingFrame) {
                // This frame shows the new solution: present it, wait for the GPU, and stop the clock.
                glfwSwapBuffers(window);
                glFinish();
                meas.latencyMs.push_back(1000.0 * (nowSeconds() - meas.changeStart));
                meas.awaitingFrame = false;
                meas.lastChangeTime = nowSeconds();
                if (++meas.changes >= 6) meas.phase = P::WaitIdle;
                continue;  // already swapped
              }
              break;
            case P::WaitIdle:
              if (app.scheduler()->idle()) {
                meas.takeSeconds = app.model().lastTakeSolveSeconds;
                meas.takeWallSeconds = now - meas.lastChangeTime;
                meas.phase = P::Done;
              }
              break;
            case P::Done:
              break;
          }
          if (meas.phase == Measurement::Phase::Done) {
            auto mean = [](const std::vector<double>& v) {
              double s = 0;
              for (double x : v) s += x;
              return v.empty() ? 0.0 : s / v.size();
            };
            auto arr = [](const std::vector<double>& v) {
              core::Json a = core::Json::array();
              for (double x : v) a.push(x);
              return a;
            };
            core::Json j = core::Json::object();
            j.set("gl", render::GlRenderer::contextDescription());
            j.set("window", std::to_string(fbW) + "x" + std::to_string(fbH));
            j.set("views", app.numViews());
            j.set("document", app.model().rigInfo);
            j.set("playback_fps", meas.fps);
            j.set("visible_resolve_ms", arr(meas.visibleMs));
            j.set("slider_to_viewport_ms", arr(meas.latencyMs));
            j.set("visible_resolve_ms_mean", mean(meas.visibleMs));
            j.set("slider_to_viewport_ms_mean", mean(meas.latencyMs));
            j.set("take_resolve_s", meas.takeSeconds);
            j.set("take_resolve_wall_s", meas.takeWallSeconds);
            std::cout << j.dump() << "\n";
            if (!w.measureOut.empty()) core::writeFileAtomic(w.measureOut, j.dump() + "\n");
            break;
          }
        }

        glfwSwapBuffers(window);
        ++fpsFrames;
        if (now - fpsStart >= 1.0) {
          app.setMeasuredFps(fpsFrames / (now - fpsStart));
          fpsFrames = 0;
          fpsStart = now;
        }
        if (app.quitRequested()) break;
        if (headless && now - start > w.timeoutSeconds) {
          std::cerr << "blendmap-studio: gave up after " << w.timeoutSeconds
                    << " s waiting for the scene to be solved and drawn\n";
          code = kExitRenderFailed;
          break;
        }
      }
    }
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}

}  // namespace blendmap::studio
