// Deform mode. The idea: cage coordinates are computed once per (model, cage) pair, after which
// every pose of the cage gives the model's positions by one dense product (deform_into). So the
// UI keeps only the cage's vertex positions as its state (with an undo stack of earlier poses),
// and re-derives the model from them whenever they change. Picking projects the cage vertices
// with the camera and works in screen space; a drag moves the selection in the plane through its
// centroid parallel to the screen, or along one axis.
#include "app/deform.h"

#include <imgui.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "app/picking.h"
#include "app/viewer.h"
#include "core/errors.h"
#include "core/mesh_io.h"

namespace autocage::app {

namespace {

constexpr float kPickRadius = 14;   // pixels: a click this near a vertex picks it
constexpr float kClickSlop = 4;     // pixels: a press that moves less is a click
constexpr size_t kUndoDepth = 200;  // cage poses kept

bool has_cage(const Viewer& v) { return v.snap.state.stage == Stage::Cage && v.snap.state.cage; }

std::string report(Viewer& v, const std::string& error, const std::string& done) {
  if (error.empty()) {
    if (!done.empty()) set_status(v, done, false);
  } else {
    set_status(v, error, true);
  }
  return error;
}

std::string need_binding(const Viewer& v) {
  if (bind_pending(v)) return "the binding is still being computed";
  if (!v.deform.binding) {
    return has_cage(v) ? "not bound: bind the model to the cage first (bind mvc|green)"
                       : "there is no cage yet: run the pipeline to the cage, then bind";
  }
  return "";
}

void push_undo(DeformSession& d) {
  d.undo.push_back(d.cage);
  if (d.undo.size() > kUndoDepth) d.undo.erase(d.undo.begin());
}

// Forgets the binding and puts the undeformed model and the state's cage back on screen.
void restore_display(Viewer& v) {
  DeformSession& d = v.deform;
  if (!d.showing) return;
  if (v.snap.model) v.renderer->set_model(*v.snap.model);
  v.renderer->set_cage_override(nullptr);
  d.showing = false;
}

void drop_binding(Viewer& v) {
  DeformSession& d = v.deform;
  restore_display(v);
  d.binding.reset();
  d.model.reset();
  d.cage.clear();
  d.undo.clear();
  d.selected.clear();
  d.gesture = DeformGesture::None;
  d.shown_model = Mesh{};
  d.shown_cage = Mesh{};
}

Mesh deformed_model(const DeformSession& d) {
  Mesh m;
  deform_into(*d.binding, d.cage, m.V);
  m.F = d.model->F;
  return m;
}

Mesh deformed_cage(const DeformSession& d) {
  Mesh m;
  m.V = d.cage;
  m.F = d.binding->cage.F;
  return m;
}

ScreenView screen_view(const Viewer& v) {
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  return ScreenView::of(v.camera, size.x, size.y);
}

bool is_selected(const DeformSession& d, int i) {
  return std::binary_search(d.selected.begin(), d.selected.end(), i);
}

void set_selection(DeformSession& d, std::vector<int> indices) {
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  d.selected = std::move(indices);
}

// The move for a mouse offset (dx, dy) from the press, anchored at the selection's centroid.
Vec3 drag_delta(const Viewer& v, float dx, float dy) {
  const DeformSession& d = v.deform;
  Vec3 centroid = Vec3::Zero();
  for (int i : d.selected) centroid += d.drag_start[i];
  centroid /= static_cast<double>(std::max<size_t>(1, d.selected.size()));
  return drag_offset(v.camera, ImGui::GetIO().DisplaySize.y, centroid, dx, dy, d.axis);
}

}  // namespace

bool bind_pending(const Viewer& v) { return v.deform.pending.valid(); }

std::string start_bind(Viewer& v, CoordinateType type) {
  DeformSession& d = v.deform;
  if (!has_cage(v) || !v.snap.model) {
    return report(v, "there is no cage yet: run the pipeline to the cage, then bind", "");
  }
  if (bind_pending(v)) return report(v, "a binding is already being computed", "");
  d.enabled = true;
  d.type = type;
  d.bind_error.clear();
  d.pending_type = type;
  d.pending_model_id = v.snap.model_id;
  d.pending_revision = v.snap.revision;
  d.pending_model = v.snap.model;
  const std::shared_ptr<const Mesh> model = v.snap.model, cage = v.snap.state.cage;
  d.pending = std::async(std::launch::async, [model, cage, type] {
    return std::make_shared<const CageBinding>(bind_to_cage(model->V, *cage, type));
  });
  set_status(v, std::string("binding the model to the cage (") + coordinate_type_name(type) + ")",
             false);
  return "";
}

std::string select_cage_vertices(Viewer& v, const std::vector<int>& indices) {
  DeformSession& d = v.deform;
  if (!has_cage(v)) return report(v, "there is no cage yet: run the pipeline to the cage", "");
  const int n = static_cast<int>(d.binding ? d.cage.size() : v.snap.state.cage->V.size());
  for (int i : indices) {
    if (i < 0 || i >= n) {
      return report(v,
                    "cage vertex " + std::to_string(i) + " is out of range (the cage has " +
                        std::to_string(n) + " vertices)",
                    "");
    }
  }
  set_selection(d, indices);
  return report(v, "", std::to_string(d.selected.size()) + " cage vertices selected");
}

std::string move_selection(Viewer& v, const Vec3& delta) {
  DeformSession& d = v.deform;
  std::string error = need_binding(v);
  if (error.empty() && d.selected.empty()) error = "no cage vertex is selected";
  if (!error.empty()) return report(v, error, "");
  push_undo(d);
  for (int i : d.selected) d.cage[i] += delta;
  d.dirty = true;
  return report(v, "", "moved " + std::to_string(d.selected.size()) + " cage vertices");
}

std::string undo_deform(Viewer& v) {
  DeformSession& d = v.deform;
  std::string error = need_binding(v);
  if (error.empty() && d.undo.empty()) error = "nothing to undo";
  if (!error.empty()) return report(v, error, "");
  d.cage = std::move(d.undo.back());
  d.undo.pop_back();
  d.dirty = true;
  return report(v, "", "undone (" + std::to_string(d.undo.size()) + " steps left)");
}

std::string reset_deform(Viewer& v) {
  DeformSession& d = v.deform;
  const std::string error = need_binding(v);
  if (!error.empty()) return report(v, error, "");
  if (d.cage != d.binding->cage.V) {
    push_undo(d);
    d.cage = d.binding->cage.V;
    d.dirty = true;
  }
  return report(v, "", "the cage is back in its rest pose");
}

std::string export_deformed_model(Viewer& v, const std::string& path) {
  std::string error = need_binding(v);
  if (error.empty()) {
    try {
      write_mesh(path, v.snap.frame.to_model(deformed_model(v.deform)));
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  return report(v, error, "wrote the deformed model to " + path);
}

std::string export_deformed_cage(Viewer& v, const std::string& path) {
  std::string error = need_binding(v);
  if (error.empty()) {
    try {
      write_mesh(path, v.snap.frame.to_model(deformed_cage(v.deform)));
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  return report(v, error, "wrote the deformed cage to " + path);
}

void drop_stale_binding(Viewer& v) {
  DeformSession& d = v.deform;
  if (d.binding && (d.model_id != v.snap.model_id || d.revision != v.snap.revision)) {
    drop_binding(v);  // the cage it was made for is gone
  }
}

void update_deform(Viewer& v) {
  DeformSession& d = v.deform;
  if (bind_pending(v) && d.pending.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    std::shared_ptr<const CageBinding> binding;
    try {
      binding = d.pending.get();
    } catch (const std::exception& e) {
      d.bind_error = std::string("bind failed: ") + e.what();
      set_status(v, d.bind_error, true);
    }
    d.pending = {};
    const bool stale =
        d.pending_model_id != v.snap.model_id || d.pending_revision != v.snap.revision;
    if (binding && stale) {
      d.bind_error = "the pipeline changed while binding: bind again";
      set_status(v, d.bind_error, true);
    } else if (binding) {
      std::vector<int> selected = d.selected;  // a rebind of the same cage keeps the selection
      const size_t old_size = d.cage.size();
      drop_binding(v);
      d.binding = std::move(binding);
      if (old_size == d.binding->cage.V.size()) d.selected = std::move(selected);
      d.model = d.pending_model;
      d.model_id = d.pending_model_id;
      d.revision = d.pending_revision;
      d.cage = d.binding->cage.V;
      d.dirty = true;
      set_status(v,
                 std::string("bound ") + std::to_string(d.binding->num_points()) +
                     " points to the cage (" + coordinate_type_name(d.type) + ")",
                 false);
    }
    d.pending_model.reset();
  }
  drop_stale_binding(v);
  if (!d.enabled || !d.binding) {
    restore_display(v);
    return;
  }
  if (!d.dirty && d.showing) return;
  try {
    // In place: a drag re-derives the model every frame, so keep the buffers (and faces).
    if (d.shown_model.F.empty()) d.shown_model.F = d.model->F;
    if (d.shown_cage.F.empty()) d.shown_cage.F = d.binding->cage.F;
    deform_into(*d.binding, d.cage, d.shown_model.V);
    d.shown_cage.V = d.cage;
    v.renderer->set_model(d.shown_model);
    v.renderer->set_cage_override(&d.shown_cage);
    d.showing = true;
  } catch (const std::exception& e) {
    set_status(v, e.what(), true);
  }
  d.dirty = false;
}

bool handle_deform_input(Viewer& v) {
  DeformSession& d = v.deform;
  ImGuiIO& io = ImGui::GetIO();
  if (!d.enabled || !d.binding) {
    d.gesture = DeformGesture::None;
    return false;
  }
  if (!io.WantCaptureKeyboard) {
    const int axis_keys[3] = {GLFW_KEY_X, GLFW_KEY_Y, GLFW_KEY_Z};
    for (int k = 0; k < 3; ++k) {
      if (io.KeyCtrl || !ImGui::IsKeyPressed(axis_keys[k], false)) continue;
      d.axis = d.axis == k ? -1 : k;  // the same key again frees the axis
    }
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) undo_deform(v);
  }

  const ImVec2 mouse = io.MousePos;
  if (ImGui::IsMouseClicked(0) && !io.WantCaptureMouse) {
    d.press_x = mouse.x;
    d.press_y = mouse.y;
    d.drag_moved = false;
    const int near = pick_nearest(screen_view(v), d.cage, glm::vec2(mouse.x, mouse.y), kPickRadius);
    if (io.KeyCtrl) {
      d.gesture = DeformGesture::Box;
    } else if (near >= 0 && is_selected(d, near) && !io.KeyShift) {
      d.gesture = DeformGesture::Move;
      d.drag_start = d.cage;
    } else {
      d.gesture = DeformGesture::Click;
    }
  }
  const float dx = mouse.x - d.press_x, dy = mouse.y - d.press_y;
  const bool far = dx * dx + dy * dy > kClickSlop * kClickSlop;
  if (d.gesture == DeformGesture::Move && io.MouseDown[0] && (far || d.drag_moved)) {
    const Vec3 delta = drag_delta(v, dx, dy);
    if (!d.drag_moved) d.undo.push_back(d.drag_start);
    d.drag_moved = true;
    d.cage = d.drag_start;
    for (int i : d.selected) d.cage[i] += delta;
    d.dirty = true;
  }
  if (d.gesture == DeformGesture::Click && io.MouseDown[0] && far) {
    d.gesture = DeformGesture::None;  // a drag: the camera orbits as usual
  }
  if (ImGui::IsMouseReleased(0)) {
    if (d.gesture == DeformGesture::Move && !d.drag_moved) {
      d.gesture = DeformGesture::Click;  // a click on a selected vertex: select it alone
    }
    if (d.gesture == DeformGesture::Click) {
      const int near =
          pick_nearest(screen_view(v), d.cage, glm::vec2(mouse.x, mouse.y), kPickRadius);
      if (io.KeyShift) {
        if (near >= 0) {
          std::vector<int> s = d.selected;
          if (is_selected(d, near)) {
            s.erase(std::find(s.begin(), s.end(), near));
          } else {
            s.push_back(near);
          }
          set_selection(d, s);
        }
      } else {
        set_selection(d, near >= 0 ? std::vector<int>{near} : std::vector<int>{});
      }
    } else if (d.gesture == DeformGesture::Box) {
      std::vector<int> s = io.KeyShift ? d.selected : std::vector<int>{};
      for (int i : points_in_rect(screen_view(v), d.cage, glm::vec2(d.press_x, d.press_y),
                                  glm::vec2(mouse.x, mouse.y))) {
        s.push_back(i);
      }
      set_selection(d, s);
    }
    const bool took = d.gesture == DeformGesture::Move || d.gesture == DeformGesture::Box;
    d.gesture = DeformGesture::None;
    return took;
  }
  return d.gesture == DeformGesture::Move || d.gesture == DeformGesture::Box;
}

void draw_deform_overlay(Viewer& v) {
  const DeformSession& d = v.deform;
  if (!d.enabled || !d.binding) return;
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  const ScreenView view = screen_view(v);
  for (size_t i = 0; i < d.cage.size(); ++i) {
    glm::vec2 s;
    if (!view.project(d.cage[i], s)) continue;
    const ImVec2 p(s.x, s.y);
    if (is_selected(d, static_cast<int>(i))) {
      draw->AddCircleFilled(p, 5.0f, IM_COL32(255, 150, 40, 255));
      draw->AddCircle(p, 6.0f, IM_COL32(30, 20, 10, 255));
    } else {
      draw->AddCircleFilled(p, 2.5f, IM_COL32(200, 220, 255, 180));
    }
  }
  if (d.gesture == DeformGesture::Box) {
    const ImVec2 a(d.press_x, d.press_y), b = ImGui::GetIO().MousePos;
    draw->AddRectFilled(a, b, IM_COL32(120, 170, 255, 40));
    draw->AddRect(a, b, IM_COL32(120, 170, 255, 200));
  }
}

void deform_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Deform", ImGuiTreeNodeFlags_DefaultOpen)) return;
  DeformSession& d = v.deform;
  const bool cage = has_cage(v);
  if (!cage) {
    ImGui::TextDisabled("run the pipeline to the cage to deform the model with it");
  }
  ImGui::BeginDisabled(!cage);
  if (ImGui::Checkbox("deform mode", &d.enabled) && d.enabled && !d.binding && !bind_pending(v)) {
    start_bind(v, d.type);  // nothing to show until the model is bound
  }
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("Show the model deformed by the cage. Off: the undeformed model.");
  }
  ImGui::SameLine();
  int type = d.type == CoordinateType::Green ? 1 : 0;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::Combo("##coords", &type, "mean value\0Green\0")) {
    d.type = type == 1 ? CoordinateType::Green : CoordinateType::MeanValue;
    if (d.binding) start_bind(v, d.type);  // rebind: the pose is lost with the old binding
  }
  ImGui::BeginDisabled(bind_pending(v));
  if (ImGui::Button(d.binding ? "Rebind" : "Bind", ImVec2(-1, 0))) start_bind(v, d.type);
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("Compute the model's coordinates in the cage (a fraction of a second).");
  }
  ImGui::EndDisabled();
  if (bind_pending(v)) ImGui::TextDisabled("binding...");
  if (!d.binding) return;

  ImGui::Text("%zu of %zu cage vertices selected", d.selected.size(), d.cage.size());
  const char* axes[] = {"view plane", "x only", "y only", "z only"};
  int axis = d.axis + 1;
  ImGui::SetNextItemWidth(-80);
  if (ImGui::Combo("drag", &axis, axes, 4)) d.axis = axis - 1;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("X, Y, Z toggle the axis constraint.");
  const float w = (ImGui::GetContentRegionAvail().x - 2 * ImGui::GetStyle().ItemSpacing.x) / 3;
  ImGui::BeginDisabled(d.undo.empty());
  if (ImGui::Button("Undo", ImVec2(w, 0))) undo_deform(v);
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Reset", ImVec2(w, 0))) reset_deform(v);
  ImGui::SameLine();
  if (ImGui::Button("Select none", ImVec2(w, 0))) d.selected.clear();
  ImGui::TextDisabled(
      "click: pick, shift+click: add/remove, ctrl+drag: box, drag a selected vertex: move, "
      "ctrl+Z: undo");
}

}  // namespace autocage::app
