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
#include "app/recorder.h"
#include "app/script.h"
#include "app/teach.h"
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

/// A screenshot asked for this frame: taken after the 3D view (or after the panels with `ui`), or
/// drawn offscreen at width x height when they are set.
struct ScreenshotRequest {
  std::string path;
  bool ui = false;
  int width = 0, height = 0;  // 0: the window's
};

/// What a colour map on the net or cage means, for its legend.
struct Legend {
  std::string title;                                     // empty: no colour map shown
  double lo = 0, hi = 0;                                 // a scale's ends (scale_color 0..1)
  std::vector<std::pair<std::string, glm::vec3>> kinds;  // or categories, each its colour
};

/// What the view shows to teach with (teach_view.cpp): the request it made of the worker and what
/// it built for the renderer from the snapshot's answer.
struct TeachView {
  TeachRequest request;  // the pick and the overlays, as posted to the worker
  int tree_depth = 1;    // the depth tree-depth shows
  bool magnify = true;   // spread a picked vertex's candidates out so they can be told apart
  Vec3 pick_position = Vec3::Zero();  // where the picked vertex was: it is followed from there
  size_t pick_mesh_size = 0;          // the vertex count of the mesh it was picked on

  // Built for the renderer from the snapshot (when `built_key` changes).
  std::string built_key;
  render::Overlay overlay;
  std::vector<glm::vec3> cage_colors;  // empty: the layers' own colours
  double magnification = 1;            // of the candidates' offsets as drawn
  // The colour map's, the picked vertex's candidates', the other overlays' marks.
  Legend legend, candidates, marks;

  // A left press on the 3D view that may become a click (a pick).
  bool pressed = false;
  float press_x = 0, press_y = 0;
};

/// A recording in progress: each frame that shows a new state is one frame of it.
struct RecordSession {
  std::unique_ptr<Recorder> recorder;
  int width = 0, height = 0;   // 0: the window's
  bool ui = false;             // the panels too
  bool capture = false;        // this frame shows a new state: record it once drawn
  size_t first = 0, last = 0;  // history indices of the first and last states recorded
  std::string error;           // why a frame could not be recorded (the recording stops)
  uint64_t stop_ticket = 0;    // the worker request that stops the queueing, once asked
  std::string result;          // how the last recording ended: an error, or ""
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
  bool waiting_figure = false;  // figure: the worker makes its states
  bool waiting_record = false;  // record stop: the recording ends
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
  TeachView teach;
  RecordSession record;
  std::string figure_path = "figure.png", image_size = "";  // Export panel
  std::string record_path = "contraction.mp4";
  float record_fps = 10;
  uint64_t figure_ticket = 0;  // the Export panel's figure, while the worker makes its states
  int figure_width = 1800, figure_height = 1200;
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
/// A PNG of the view, taken as this frame is drawn: at the window's size, or offscreen at
/// width x height (both > 0).
void request_screenshot(Viewer& v, const std::string& path, bool ui, int width = 0, int height = 0);
std::string next_screenshot_path(Viewer& v);
void set_status(Viewer& v, const std::string& text, bool error);
void set_layer_visible(Viewer& v, render::Layer layer, bool visible);

// Teaching (teach_view.cpp): the pick, the overlays and their legends.
/// Picks vertex `vertex` of the net or cage shown (-1: none); the error if it has none such.
std::string pick_vertex(Viewer& v, int vertex, uint64_t* ticket = nullptr);
/// Turns an overlay on or off (depth: tree-depth's, -1 unchanged); returns the worker ticket.
uint64_t set_overlay(Viewer& v, Overlay overlay, bool on, int depth = -1);
/// After a new snapshot: follows the picked vertex, and rebuilds the overlay and the cage colours
/// for the renderer when what they show changed.
void update_teach_view(Viewer& v);
/// The scene as it is drawn: the Display panel's, with the net or cage recoloured by a colour map.
render::Scene shown_scene(const Viewer& v);
/// Frames the camera on the picked vertex and its ring.
void frame_pick(Viewer& v);
/// A left click on the 3D view (not in deform mode) picks the vertex under it.
void handle_pick_input(Viewer& v);
/// Where the overlay's marks (and the coloured mesh) land on screen, "x0,y0-x1,y1" in pixels from
/// the top left; "none" if nothing is drawn.
std::string overlay_screen_rect(const Viewer& v, bool mesh);
void draw_legend(Viewer& v);   // over the 3D view
void vertex_panel(Viewer& v);  // the right column's "Vertex" section

// Images (capture.cpp): stills of any size, recordings, the figure.
/// The 3D view (and the panels with `ui`) drawn offscreen at width x height.
render::Image view_image(Viewer& v, int width, int height, bool ui);
/// Starts recording (the error, or ""); `ticket`: the worker request that begins the queueing.
std::string start_recording(Viewer& v, const std::string& path, double fps, int width, int height,
                            bool ui, uint64_t* ticket = nullptr);
/// Once the window is drawn (with the panels if the recording has them): records it if it shows
/// a new state.
void record_frame(Viewer& v);
/// Asks for the recording to end once every state shown so far is in it (finish_recording).
std::string request_stop_recording(Viewer& v);
/// Each frame, after the snapshot: ends a recording whose stop the worker has reached; the
/// result (an error or "") goes to RecordSession::result and a summary to stdout.
void finish_recording(Viewer& v);
/// Asks the worker for the figure's states (running the pipeline to the cage if needed).
uint64_t request_figure(Viewer& v);
/// Draws the figure from the snapshot's states and writes it; the error or "".
std::string write_figure(Viewer& v, const std::string& path, int width, int height);
/// Each frame: writes the Export panel's figure once the worker has made its states.
void finish_figure(Viewer& v);

// Panels (panels.cpp): every ImGui window of one frame.
void draw_panels(Viewer& v);

// Script (script_runner.cpp): starts or finishes at most one command per frame.
void advance_script(Viewer& v);
/// After each frame: gives a running measure-fps the frame's interval (seconds).
void record_script_frame(Viewer& v, double seconds);

}  // namespace autocage::app
