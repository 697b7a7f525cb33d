// Images of the view beyond the window: stills of any size and recordings drawn offscreen
// (Renderer::render_image, the panels drawn into each tile by ImGui's own renderer with their
// draw data scaled to the image), a recording's frames, and the paper's Figure 1.
#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <cstdio>

#include "app/viewer.h"
#include "core/errors.h"
#include "render/figure.h"
#include "render/text.h"

namespace autocage::app {

namespace {

// The recording's frame of this frame's view: the window as drawn, or drawn again offscreen.
render::Image recorded_image(Viewer& v) {
  const RecordSession& r = v.record;
  if (r.width > 0 && (r.width != v.width || r.height != v.height)) {
    return view_image(v, r.width, r.height, r.ui);
  }
  return v.renderer->read_pixels(v.width, v.height);
}

}  // namespace

render::Image view_image(Viewer& v, int width, int height, bool ui) {
  render::Scene scene = shown_scene(v);
  scene.pixel_scale = v.height > 0 ? std::max(1.0f, static_cast<float>(height) / v.height) : 1.0f;
  ImDrawData* panels = ui ? ImGui::GetDrawData() : nullptr;
  const auto over = [&](const render::ImageTile& tile) {
    if (!panels || !panels->Valid) return;
    // The panels' draw data, scaled to the image and moved to the tile.
    ImDrawData d = *panels;
    const float sx = static_cast<float>(tile.image_width) / panels->DisplaySize.x;
    const float sy = static_cast<float>(tile.image_height) / panels->DisplaySize.y;
    d.DisplayPos = ImVec2(panels->DisplayPos.x + tile.x / sx, panels->DisplayPos.y + tile.y / sy);
    d.DisplaySize = ImVec2(tile.width / sx, tile.height / sy);
    d.FramebufferScale = ImVec2(sx, sy);
    ImGui_ImplOpenGL3_RenderDrawData(&d);
  };
  return v.renderer->render_image(scene, v.camera, width, height, over);
}

std::string start_recording(Viewer& v, const std::string& path, double fps, int width, int height,
                            bool ui, uint64_t* ticket) {
  RecordSession& r = v.record;
  std::string error;
  if (r.recorder) {
    error = "record: already recording to " + r.recorder->path() + " (record stop first)";
  } else {
    try {
      r.recorder = std::make_unique<Recorder>(path, fps);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (!error.empty()) {
    set_status(v, error, true);
    return error;
  }
  r.width = width;
  r.height = height;
  r.ui = ui;
  r.capture = false;
  r.error.clear();
  Request request;
  request.kind = Request::Kind::Record;
  request.on = true;
  const uint64_t posted = post(v, request);
  if (ticket) *ticket = posted;
  set_status(v, "recording to " + path + " (" + r.recorder->encoder() + ")", false);
  return "";
}

void record_frame(Viewer& v) {
  RecordSession& r = v.record;
  if (!r.capture) return;
  r.capture = false;
  if (!r.recorder || !r.error.empty()) return;
  try {
    r.recorder->add(recorded_image(v));
    if (r.recorder->frames() == 1) r.first = v.snap.cursor;
    r.last = v.snap.cursor;
  } catch (const std::exception& e) {
    r.error = e.what();
    set_status(v, r.error, true);
  }
}

std::string request_stop_recording(Viewer& v) {
  RecordSession& r = v.record;
  if (!r.recorder || r.stop_ticket) {
    const std::string error = "record stop: not recording";
    set_status(v, error, true);
    return error;
  }
  Request request;
  request.kind = Request::Kind::Record;
  request.on = false;
  r.stop_ticket = post(v, request);
  return "";
}

void finish_recording(Viewer& v) {
  RecordSession& r = v.record;
  if (!r.recorder || !r.stop_ticket || v.snap.done_ticket < r.stop_ticket) return;
  // The worker has stopped queueing, and the view has shown (and recorded) every state it queued
  // before: the newest snapshot is never ahead of the queue.
  std::unique_ptr<Recorder> recorder = std::move(r.recorder);
  r.stop_ticket = 0;
  std::string error = r.error;
  if (error.empty()) {
    try {
      const int frames = recorder->finish();
      char text[512];
      std::snprintf(text, sizeof text, "record: %d frames of the states %zu to %zu to %s (%s)",
                    frames, r.first, r.last, recorder->path().c_str(), recorder->encoder().c_str());
      std::printf("%s\n", text);
      std::fflush(stdout);
      set_status(v, text, false);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (!error.empty()) set_status(v, error, true);
  r.result = error;
}

uint64_t request_figure(Viewer& v) {
  Request request;
  request.kind = Request::Kind::Figure;
  return post(v, request);
}

std::string write_figure(Viewer& v, const std::string& path, int width, int height) {
  std::string error;
  if (!v.snap.figure || !v.snap.model) {
    error = "figure: the figure's states are not made yet";
  } else {
    try {
      const render::Font font(render::Font::default_path());
      // A renderer of its own: the view's keeps what it shows (the deformed model, the overlay).
      render::Renderer renderer;
      render::Camera view = v.camera;
      const render::Image figure =
          render::render_figure(renderer, *v.snap.model, *v.snap.figure, width, height, view, font);
      render::write_png(path, figure);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (!error.empty()) {
    set_status(v, error, true);
    return error;
  }
  set_status(
      v, "wrote Figure 1 (" + std::to_string(width) + "x" + std::to_string(height) + ") to " + path,
      false);
  return "";
}

}  // namespace autocage::app

namespace autocage::app {

void finish_figure(Viewer& v) {
  if (!v.figure_ticket || v.snap.done_ticket < v.figure_ticket) return;
  v.figure_ticket = 0;
  write_figure(v, v.figure_path, v.figure_width, v.figure_height);
}

}  // namespace autocage::app
