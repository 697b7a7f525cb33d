// The viewer's state as plain structs, and the actions that panels, keys and scripts share. The
// frame order is fixed (see run_viewer): events, snapshot, script, UI, 3D view, panels, swap.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/deform.h"
#include "app/frame_stats.h"
#include "app/script.h"
#include "app/worker.h"
#include "core/pipeline.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "render/window_copy.h"

struct GLFWwindow;

namespace autocage::app {

/// The pipeline's defaults, but that the viewer measures every finished cage's distances.
PipelineOptions viewer_default_options();

struct ViewerArgs {
  std::string model;               // empty: the default bunny if it can be found
  std::string script;              // --script FILE
  int width = 1280, height = 800;  // --size WxH: the window's initial size
};

/// A screenshot asked for this frame: taken after the 3D view (or after the panels with `ui`).
struct ScreenshotRequest {
  std::string path;
  bool ui = false;
};

/// The --script being executed, one command per frame, waiting on the worker where needed.
struct ScriptRunner {
  Script script;
  bool active = false;
  size_t next = 0;  // index of the next command to start
  const ScriptCommand* running = nullptr;
  uint64_t ticket = 0;  // the worker request `running` waits for
  int frames_left = 0;  // wait-frames
  bool waiting_screenshot = false;
  bool waiting_bind = false;
  std::optional<std::string> screenshot_error;
  std::vector<double> measured;  // measure-fps: the frame intervals so far (seconds)
  int measured_playing = 0;      // how many of them were while the contraction played
  int measured_states = 0;       // how many new pipeline states (revisions) they showed
  uint64_t measured_revision = 0;
  std::optional<FrameStats> last_fps;  // the last finished measure-fps, for expect-fps
  int exit_code = -1;                  // >= 0: leave with this code
};

/// The last finished window (3D view and panels) and the panels' draw data it was made from.
struct WindowCache {
  render::WindowCopy pixels;  // a GL object: freed with the context
  bool valid = false;         // pixels hold the window as the last frame left it
  std::vector<char> panels, next_panels;
};

struct Viewer {
  GLFWwindow* window = nullptr;
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<Worker> worker;
  Snapshot snap;  // this frame's copy of the worker's state
  uint64_t uploaded_model_id = 0, uploaded_revision = 0;

  // Display.
  render::Scene scene = render::Scene::for_stage(Stage::Model);
  std::array<bool, render::kLayerCount> user_visibility{};  // user changed it: keep it
  Stage scene_stage = Stage::Model;
  render::Camera camera;
  bool framed = false;  // the camera has been framed on the current model

  // Parameters (the viewer's copy; the worker gets it through set_options).
  PipelineOptions options = viewer_default_options();
  std::map<std::string, std::string> option_text;    // a text option being edited, by name
  std::map<std::string, std::string> option_errors;  // what set_option said of that text
  std::string options_error;                         // validate_options refused them

  // Model files.
  std::string path_field;
  std::vector<std::string> recent;  // newest first
  bool save_recent = true;          // not while a script runs (tests, demos)

  // Status line: the last message or error.
  std::string status;
  bool status_is_error = false;
  uint64_t seen_error_serial = 0, seen_message_serial = 0;

  float play_rate = 10;  // iterations per second
  bool show_help = false;
  std::string cage_path = "cage.obj", report_path = "report.json";
  std::string deformed_path = "deformed.obj", deformed_cage_path = "deformed-cage.obj";
  std::string screenshot_dir = ".";
  std::optional<ScreenshotRequest> screenshot;
  int screenshot_count = 0;
  int frame = 0;
  FrameHistory frame_times;  // intervals between the starts of the last frames
  FrameHistory frame_work;   // the part of each spent working (before the frame-rate cap's sleep)
  FrameStats shown_rate, shown_work;  // what the Display panel shows, refreshed twice a second
  int width = 0, height = 0;          // framebuffer size

  DeformSession deform;
  ScriptRunner script;
  WindowCache window_cache;
};

/// Runs the window until it closes or the script quits; returns the exit code.
int run_viewer(const ViewerArgs& args);

// Actions (viewer.cpp). Failures go to the status line; those that return a string return the
// error ("" on success) so the script can fail on it.
uint64_t open_model(Viewer& v, const std::string& path);
uint64_t apply_options(Viewer& v);
uint64_t post(Viewer& v, Request request);
void frame_model(Viewer& v);
std::string export_cage(Viewer& v, const std::string& path);
uint64_t export_report(Viewer& v, const std::string& path);  // on the worker: a ticket
void request_screenshot(Viewer& v, const std::string& path, bool ui);
std::string next_screenshot_path(Viewer& v);
void set_status(Viewer& v, const std::string& text, bool error);
void set_layer_visible(Viewer& v, render::Layer layer, bool visible);

// Panels (panels.cpp): every ImGui window of one frame.
void draw_panels(Viewer& v);

// Script (script_runner.cpp): starts or finishes at most one command per frame.
void advance_script(Viewer& v);
/// After each frame: gives a running measure-fps the frame's interval (seconds).
void record_script_frame(Viewer& v, double seconds);

}  // namespace autocage::app
