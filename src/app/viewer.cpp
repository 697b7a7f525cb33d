// The window, the frame loop and the actions shared by panels, keys and scripts. Frame order:
// events -> worker snapshot -> uploads -> script -> ImGui panels -> 3D view -> (3D screenshot) ->
// panels drawn -> (UI screenshot) -> swap; a frame equal to the last one copies the kept window
// instead of drawing the view and the panels. Shutdown mirrors init: worker, renderer, ImGui,
// window.
#include "app/viewer.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "core/errors.h"
#include "core/mesh_io.h"
#include "render/window_copy.h"

namespace autocage::app {

namespace fs = std::filesystem;

namespace {

constexpr size_t kRecentCount = 8;
constexpr int kPanelsWidth = 340 + 320;  // panels.cpp's two columns

std::string recent_file() {
  const char* home = std::getenv("HOME");
  return home ? std::string(home) + "/.config/autocage/recent.txt" : std::string();
}

std::vector<std::string> load_recent() {
  std::vector<std::string> recent;
  const std::string file = recent_file();
  if (file.empty()) return recent;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line) && recent.size() < kRecentCount) {
    if (!line.empty()) recent.push_back(line);
  }
  return recent;
}

void remember(Viewer& v, const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  const std::string entry = ec ? path : absolute.lexically_normal().string();
  v.recent.erase(std::remove(v.recent.begin(), v.recent.end(), entry), v.recent.end());
  v.recent.insert(v.recent.begin(), entry);
  if (v.recent.size() > kRecentCount) v.recent.resize(kRecentCount);
  const std::string file = recent_file();
  if (!v.save_recent || file.empty()) return;
  try {  // a convenience: failing to save it is not worth an error
    fs::create_directories(fs::path(file).parent_path());
    std::string text;
    for (const std::string& r : v.recent) text += r + "\n";
    write_file_atomic(file, text);
  } catch (const std::exception&) {
  }
}

// Uploads what changed since the last frame and lets the default look follow the stage.
void sync_snapshot(Viewer& v) {
  // While recording, every new state comes through the queue, one a frame, and is recorded.
  const bool queued = v.worker->next_snapshot(&v.snap);
  if (queued && v.record.recorder) v.record.capture = true;
  const Snapshot& s = v.snap;
  if (s.model && s.model_id != v.uploaded_model_id) {
    v.renderer->set_model(*s.model);
    v.uploaded_model_id = s.model_id;
    v.uploaded_revision = 0;
    v.framed = false;
    v.path_field = s.model_path;
    remember(v, s.model_path);
  }
  if (s.model && !v.framed) {
    frame_model(v);
    v.framed = true;
  }
  if (s.model) {
    update_teach_view(v);
    // Skips what is unchanged: the state's products, and the colours of the net or cage.
    v.renderer->set_state(s.state, &v.teach.cage_colors);
    v.uploaded_revision = s.revision;
  }
  drop_stale_binding(v);
  if (s.state.stage != v.scene_stage) {
    const render::Scene defaults = render::Scene::for_stage(s.state.stage);
    for (int i = 0; i < render::kLayerCount; ++i) {
      if (!v.user_visibility[i]) v.scene.layers[i].visible = defaults.layers[i].visible;
    }
    v.scene_stage = s.state.stage;
  }
  if (s.message_serial != v.seen_message_serial) {
    v.seen_message_serial = s.message_serial;
    set_status(v, s.message, false);
  }
  if (s.error_serial != v.seen_error_serial) {
    v.seen_error_serial = s.error_serial;
    set_status(v, s.error, true);
  }
}

void handle_input(Viewer& v) {
  ImGuiIO& io = ImGui::GetIO();
  const bool left_taken = handle_deform_input(v);
  handle_pick_input(v);
  if (!io.WantCaptureMouse) {
    const ImVec2 d = io.MouseDelta;
    const float h = std::max(1.0f, io.DisplaySize.y);
    if (io.MouseDown[0] && !left_taken && (d.x != 0 || d.y != 0)) {
      v.camera.orbit(-0.4f * d.x, 0.4f * d.y);
    }
    if ((io.MouseDown[1] || io.MouseDown[2]) && (d.x != 0 || d.y != 0)) {
      v.camera.pan(-2 * d.x / h, 2 * d.y / h);  // the model follows the mouse
    }
    if (io.MouseWheel != 0) v.camera.zoom(std::pow(0.88f, io.MouseWheel));
  }
  if (io.WantCaptureKeyboard) return;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space), false)) {
    Request r;
    r.kind = v.snap.playing ? Request::Kind::Pause : Request::Kind::Play;
    r.rate = v.play_rate;
    post(v, r);
  }
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow))) {
    Request r;
    r.kind = Request::Kind::Step;
    post(v, r);
  }
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_LeftArrow))) {
    Request r;
    r.kind = Request::Kind::Back;
    post(v, r);
  }
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Home), false)) {
    Request r;
    r.kind = Request::Kind::Reset;
    post(v, r);
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) frame_model(v);
  if (ImGui::IsKeyPressed(GLFW_KEY_Z, false) && !io.KeyCtrl && !v.deform.enabled) frame_pick(v);
  if (ImGui::IsKeyPressed(GLFW_KEY_S, false)) {
    request_screenshot(v, next_screenshot_path(v), io.KeyShift);
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_H, false)) v.show_help = !v.show_help;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) v.show_help = false;
}

void take_screenshot(Viewer& v) {
  const ScreenshotRequest request = *v.screenshot;
  v.screenshot.reset();
  try {
    render::write_png(request.path, request.width > 0
                                        ? view_image(v, request.width, request.height, request.ui)
                                        : v.renderer->read_pixels(v.width, v.height));
    set_status(v, "saved " + request.path, false);
    if (v.script.waiting_screenshot) v.script.screenshot_error = "";
  } catch (const std::exception& e) {
    set_status(v, e.what(), true);
    if (v.script.waiting_screenshot) v.script.screenshot_error = e.what();
  }
}

// The bytes of ImGui's draw data for this frame: equal bytes draw equal pixels.
void serialize_panels(const ImDrawData* data, std::vector<char>* out) {
  out->clear();
  if (!data) return;
  const auto append = [out](const void* p, size_t bytes) {
    const char* c = static_cast<const char*>(p);
    out->insert(out->end(), c, c + bytes);
  };
  append(&data->DisplayPos, sizeof data->DisplayPos);
  append(&data->DisplaySize, sizeof data->DisplaySize);
  append(&data->FramebufferScale, sizeof data->FramebufferScale);
  for (int n = 0; n < data->CmdListsCount; ++n) {
    const ImDrawList* list = data->CmdLists[n];
    const int counts[3] = {list->VtxBuffer.Size, list->IdxBuffer.Size, list->CmdBuffer.Size};
    append(counts, sizeof counts);
    append(list->VtxBuffer.Data, sizeof(ImDrawVert) * list->VtxBuffer.Size);
    append(list->IdxBuffer.Data, sizeof(ImDrawIdx) * list->IdxBuffer.Size);
    for (const ImDrawCmd& cmd : list->CmdBuffer) {
      append(&cmd.ClipRect, sizeof cmd.ClipRect);
      append(&cmd.TextureId, sizeof cmd.TextureId);
      append(&cmd.VtxOffset, sizeof cmd.VtxOffset);
      append(&cmd.IdxOffset, sizeof cmd.IdxOffset);
      append(&cmd.ElemCount, sizeof cmd.ElemCount);
      append(&cmd.UserCallback, sizeof cmd.UserCallback);
      append(&cmd.UserCallbackData, sizeof cmd.UserCallbackData);
    }
  }
}

// The 3D view, then the panels over it. A frame whose view and panels both equal the last frame's
// has the last frame's pixels: the second such frame keeps a copy of the window, and the ones after
// it copy that back instead of drawing the panels again, which on a software rasteriser cost more
// than the 3D view (between two iterations of a playing contraction nothing moves).
void draw_window(Viewer& v) {
  WindowCache& c = v.window_cache;
  const render::Scene scene = shown_scene(v);
  const bool same_view = v.renderer->unchanged(scene, v.camera, v.width, v.height);
  serialize_panels(ImGui::GetDrawData(), &c.next_panels);
  // Images of the 3D view alone need it drawn; those with the panels read the window; those of
  // another size are drawn offscreen once the window is done.
  const bool offscreen_shot = v.screenshot && v.screenshot->width > 0;
  const bool shot_of_view = v.screenshot && !v.screenshot->ui && !offscreen_shot;
  const RecordSession& r = v.record;
  const bool offscreen_frame = r.width > 0 && (r.width != v.width || r.height != v.height);
  const bool frame_of_view = r.capture && !r.ui && !offscreen_frame;
  const bool same = same_view && c.next_panels == c.panels && !shot_of_view && !frame_of_view;
  c.panels.swap(c.next_panels);
  const auto after_panels = [&] {
    if (v.screenshot) take_screenshot(v);
    record_frame(v);
  };
  if (same && c.valid && c.pixels.restore(v.width, v.height)) {
    after_panels();
    return;
  }
  v.renderer->draw(scene, v.camera, v.width, v.height);
  if (shot_of_view) take_screenshot(v);
  if (frame_of_view) record_frame(v);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  after_panels();
  c.valid = false;
  if (!same) return;
  c.pixels.save(v.width, v.height);
  c.valid = true;
}

void on_drop(GLFWwindow* window, int count, const char** paths) {
  auto* v = static_cast<Viewer*>(glfwGetWindowUserPointer(window));
  if (count > 0) open_model(*v, paths[0]);  // one model at a time: the first file
}

void apply_style() {
  // DejaVu Sans if the system has it (fonts-dejavu-core); ImGui's built-in font otherwise.
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  std::error_code ec;
  if (fs::is_regular_file(font, ec)) ImGui::GetIO().Fonts->AddFontFromFileTTF(font, 15.0f);
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0;
  style.FrameRounding = 3;
  style.GrabRounding = 3;
  style.WindowBorderSize = 0;
  style.FramePadding = ImVec2(6, 3);
  style.ItemSpacing = ImVec2(6, 4);
  style.Colors[ImGuiCol_WindowBg].w = 0.92f;
  style.Colors[ImGuiCol_Header] = ImVec4(0.22f, 0.32f, 0.45f, 1.0f);
  style.Colors[ImGuiCol_HeaderHovered] = ImVec4(0.28f, 0.40f, 0.56f, 1.0f);
}

std::string find_default_model() {
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / "../assets/bunny.obj");
    candidates.push_back(exe.parent_path() / "../../assets/bunny.obj");
    candidates.push_back(exe.parent_path() / "../share/autocage/assets/bunny.obj");
  }
#ifdef AUTOCAGE_SOURCE_ASSETS
  candidates.push_back(fs::path(AUTOCAGE_SOURCE_ASSETS) / "bunny.obj");
#endif
  for (const fs::path& p : candidates) {
    if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
  }
  return "";
}

}  // namespace

uint64_t post(Viewer& v, Request request) { return v.worker->post(std::move(request)); }

PipelineOptions viewer_default_options() {
  PipelineOptions o;
  o.measure = true;
  return o;
}

uint64_t open_model(Viewer& v, const std::string& path) {
  Request r;
  r.kind = Request::Kind::Open;
  r.path = path;
  r.options = v.options;
  set_status(v, "opening " + path, false);
  return post(v, r);
}

uint64_t apply_options(Viewer& v) {
  Request r;
  r.kind = Request::Kind::SetOptions;
  r.options = v.options;
  return post(v, r);
}

void frame_model(Viewer& v) {
  if (!v.snap.model) return;
  Aabb box = bounding_box(v.snap.model->V);
  if (v.snap.state.hull) box.extend(bounding_box(v.snap.state.hull->V));
  // Fit the gap between the panels, not the whole window, which they partly cover.
  const float gap = static_cast<float>(std::max(1, v.width - kPanelsWidth));
  v.camera.frame(box, v.height > 0 ? gap / static_cast<float>(v.height) : 1.0f);
}

void set_status(Viewer& v, const std::string& text, bool error) {
  v.status = text;
  v.status_is_error = error;
  if (error) std::cerr << "viewer: " << text << "\n";
}

void set_layer_visible(Viewer& v, render::Layer layer, bool visible) {
  v.scene[layer].visible = visible;
  v.user_visibility[static_cast<int>(layer)] = true;
}

std::string export_cage(Viewer& v, const std::string& path) {
  const std::shared_ptr<const Mesh>& cage = v.snap.state.cage;
  std::string error;
  if (!cage) {
    error = "there is no cage yet: run the pipeline to the net or further";
  } else {
    try {
      write_mesh(path, v.snap.frame.to_model(*cage));
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (error.empty()) {
    set_status(v, "wrote the " + std::string(stage_name(v.snap.state.stage)) + " cage to " + path,
               false);
  } else {
    set_status(v, error, true);
  }
  return error;
}

uint64_t export_report(Viewer& v, const std::string& path) {
  Request r;
  r.kind = Request::Kind::ExportReport;
  r.path = path;
  return post(v, r);
}

void request_screenshot(Viewer& v, const std::string& path, bool ui, int width, int height) {
  v.screenshot = ScreenshotRequest{path, ui, width, height};
}

std::string next_screenshot_path(Viewer& v) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return (fs::path(v.screenshot_dir) /
          ("autocage-" + std::string(stamp) + "-" + std::to_string(++v.screenshot_count) + ".png"))
      .string();
}

int run_viewer(const ViewerArgs& args) {
#ifdef __GLIBC__
  // A software rasteriser (llvmpipe) bins each frame's triangles into tens of megabytes it
  // allocates and frees again; glibc would hand that back to the kernel every frame and the next
  // frame would pay the page faults anew (on a 50k-face model that was as much as the drawing).
  // Keeping freed memory in the process costs only what the largest frame needed.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
  Viewer v;
  if (!args.script.empty()) {
    try {
      v.script.script = read_script(args.script);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return 2;
    }
    v.script.active = true;
    v.save_recent = false;
  }
  v.recent = load_recent();

  glfwSetErrorCallback([](int code, const char* text) {
    std::cerr << "glfw error " << code << ": " << text << "\n";
  });
  if (!glfwInit()) {
    std::cerr << "error: cannot open a window (is there a display? try xvfb-run)\n";
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  v.window = glfwCreateWindow(args.width, args.height, "autocage", nullptr, nullptr);
  if (!v.window) {
    std::cerr << "error: cannot create an OpenGL 3.3 core window\n";
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(v.window);
  glfwSwapInterval(1);
  if (!render::load_gl(glfwGetProcAddress)) {
    std::cerr << "error: cannot load OpenGL 3.3 functions\n";
    glfwDestroyWindow(v.window);
    glfwTerminate();
    return 1;
  }
  glfwSetWindowUserPointer(v.window, &v);
  glfwSetDropCallback(v.window, on_drop);  // before ImGui, which chains the callbacks it sets

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed in code
  apply_style();
  ImGui_ImplGlfw_InitForOpenGL(v.window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int code = 0;
  try {
    v.renderer = std::make_unique<render::Renderer>();
    v.worker = std::make_unique<Worker>([] { glfwPostEmptyEvent(); });
    const std::string model = args.model.empty() ? find_default_model() : args.model;
    if (!model.empty()) open_model(v, model);

    using Clock = std::chrono::steady_clock;
    auto last_frame = Clock::now();
    while (!glfwWindowShouldClose(v.window) && v.script.exit_code < 0) {
      // Sleep when nothing moves; the worker wakes us with an empty event when it publishes.
      const bool animating = v.script.active || v.snap.busy || v.snap.playing || v.frame < 4 ||
                             bind_pending(v) || v.record.recorder || v.figure_ticket;
      if (animating) {
        glfwPollEvents();
      } else {
        glfwWaitEventsTimeout(0.5);
      }
      glfwGetFramebufferSize(v.window, &v.width, &v.height);
      sync_snapshot(v);
      finish_recording(v);
      finish_figure(v);
      if (v.frame >= 3) advance_script(v);  // after ImGui has laid its windows out once

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      handle_input(v);
      draw_panels(v);
      draw_legend(v);
      draw_deform_overlay(v);
      ImGui::Render();
      update_deform(v);  // after the script and the panels, which may have moved the cage

      if (v.screenshot && (v.width <= 0 || v.height <= 0)) {
        v.screenshot.reset();  // a minimised window has nothing to read
        set_status(v, "no screenshot: the window has no size", true);
        if (v.script.waiting_screenshot) v.script.screenshot_error = v.status;
      }
      if (v.width > 0 && v.height > 0) draw_window(v);
      glfwSwapBuffers(v.window);
      ++v.frame;
      const auto worked = Clock::now();

      // Xvfb has no vsync: cap the loop at about 60 frames per second on the shared cores.
      const auto next = last_frame + std::chrono::milliseconds(16);
      std::this_thread::sleep_until(next);
      const auto now = Clock::now();
      const double interval = std::chrono::duration<double>(now - last_frame).count();
      record_frame(v.frame_times, interval);
      record_frame(v.frame_work, std::chrono::duration<double>(worked - last_frame).count());
      record_script_frame(v, interval);
      last_frame = now;
    }
    if (v.script.exit_code > 0) code = v.script.exit_code;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    code = 1;
  }

  if (v.deform.pending.valid()) v.deform.pending.wait();  // the bind thread reads the model
  v.worker.reset();
  v.record = RecordSession();      // an unfinished recording is abandoned
  v.window_cache = WindowCache();  // GL objects: while the context lives
  v.renderer.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(v.window);
  glfwTerminate();
  return code;
}

}  // namespace autocage::app
