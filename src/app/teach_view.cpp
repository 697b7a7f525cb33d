// The teaching view: what the worker computed with the core for the state on screen (app/teach.h)
// turned into marks for the renderer's overlay, colours for the net or cage, legends and the
// Vertex panel. Nothing is computed here but where to draw: a picked vertex's candidates lie
// within delta of it, a few pixels on screen, so their offsets are drawn magnified (the legend
// says by how much) unless the panel asks for the true scale.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "app/picking.h"
#include "app/viewer.h"

namespace autocage::app {

namespace {

constexpr float kLeftWidth = 340, kRightWidth = 320;  // panels.cpp's columns
constexpr float kPickRadius = 14;                     // pixels: a click this near picks a vertex
constexpr float kClickSlop = 4;                       // pixels: a press that moves less is a click
// A picked vertex's candidates are drawn, when magnified, this far from it as a fraction of the
// distance to its nearest ring vertex: inside its ring.
constexpr double kCandidateReach = 0.45;

const glm::vec3 kChosen(0.25f, 1.0f, 0.35f), kRing(1.0f, 0.85f, 0.25f), kBox(1.0f, 0.6f, 0.1f);
const glm::vec3 kAnchor(0.95f, 0.35f, 0.95f), kTrail(0.7f), kPlacement(0.3f, 0.95f, 1.0f);
const glm::vec3 kEdge(1.0f, 0.55f, 0.15f), kNear(0.2f, 0.75f, 0.7f), kFilled(0.6f, 0.45f, 0.9f);
const glm::vec3 kAxis[3][2] = {{{1.0f, 0.35f, 0.35f}, {0.6f, 0.12f, 0.12f}},
                               {{0.4f, 1.0f, 0.4f}, {0.12f, 0.55f, 0.12f}},
                               {{0.45f, 0.6f, 1.0f}, {0.15f, 0.22f, 0.65f}}};

glm::vec3 to_glm(const Vec3& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

glm::vec3 refusal_color(MoveRefusal r) {
  switch (r) {
    case MoveRefusal::None:
      return glm::vec3(0.55f);
    case MoveRefusal::CrossesModel:
      return {0.9f, 0.25f, 0.9f};
    case MoveRefusal::TooNear:
      return {0.95f, 0.2f, 0.2f};
    case MoveRefusal::Folds:
      return {1.0f, 0.55f, 0.1f};
    case MoveRefusal::Undone:
      return {0.3f, 0.5f, 1.0f};
    case MoveRefusal::Waiting:
      return {0.2f, 0.9f, 0.9f};
  }
  return glm::vec3(1.0f);
}

glm::vec3 verdict_color(CandidateVerdict v) {
  switch (v) {
    case CandidateVerdict::CrossesModel:
      return refusal_color(MoveRefusal::CrossesModel);
    case CandidateVerdict::TooNear:
      return refusal_color(MoveRefusal::TooNear);
    case CandidateVerdict::Folds:
      return refusal_color(MoveRefusal::Folds);
    default:
      return kChosen;
  }
}

bool refused(CandidateVerdict v) {
  return v != CandidateVerdict::Chosen && v != CandidateVerdict::Passes;
}

void segment(render::LineData& lines, const Vec3& a, const Vec3& b, const glm::vec3& color) {
  lines.vertices.push_back({to_glm(a), color});
  lines.vertices.push_back({to_glm(b), color});
}

render::Overlay::Points& point_set(render::Overlay& o, float size) {
  o.points.push_back({size, {}});
  return o.points.back();
}

// The colours of a scale over `values` (lo..hi), and its legend.
std::vector<glm::vec3> scale_colors(const std::vector<double>& values, double lo, double hi) {
  std::vector<glm::vec3> colors;
  colors.reserve(values.size());
  const double span = hi > lo ? hi - lo : 1.0;
  for (double x : values) colors.push_back(render::scale_color((x - lo) / span));
  return colors;
}

// The colour map on the net or cage: the refusals, else the energy, else the distance.
void build_colors(const Viewer& v, TeachView& t) {
  const Snapshot& s = v.snap;
  const Teach& teach = s.teach;
  t.cage_colors.clear();
  t.legend = Legend();
  if (!s.state.cage) return;
  const size_t n = s.state.cage->V.size();
  if (t.request.on(Overlay::Refused) && teach.refusals && teach.refusals->size() == n) {
    for (MoveRefusal r : *teach.refusals) t.cage_colors.push_back(refusal_color(r));
    t.legend.title = "refused in the last iteration";
    for (MoveRefusal r : {MoveRefusal::None, MoveRefusal::TooNear, MoveRefusal::CrossesModel,
                          MoveRefusal::Folds, MoveRefusal::Undone, MoveRefusal::Waiting}) {
      const long count = std::count(teach.refusals->begin(), teach.refusals->end(), r);
      if (count == 0 && r != MoveRefusal::None) continue;
      t.legend.kinds.emplace_back(std::string(refusal_name(r)) + " (" + std::to_string(count) + ")",
                                  refusal_color(r));
    }
    return;
  }
  if (t.request.on(Overlay::Energy) && teach.energies && teach.energies->size() == n) {
    const auto [lo, hi] = std::minmax_element(teach.energies->begin(), teach.energies->end());
    t.cage_colors = scale_colors(*teach.energies, *lo, *hi);
    t.legend.title = "energy of each vertex (equation 1 + attraction)";
    t.legend.lo = *lo;
    t.legend.hi = *hi;
    return;
  }
  if (t.request.on(Overlay::Distance) && teach.distances && teach.distances->size() == n) {
    const double d = s.diagonal > 0 ? s.diagonal : 1.0;
    std::vector<double> relative;
    for (double x : *teach.distances) relative.push_back(x / d);
    const double hi = *std::max_element(relative.begin(), relative.end());
    t.cage_colors = scale_colors(relative, 0.0, hi);
    t.legend.title = "distance to the model (fraction of the diagonal)";
    t.legend.lo = 0;
    t.legend.hi = hi;
  }
}

// A picked vertex's candidates, ring and the terms of equation 1 (or its collapses).
void build_pick(const Viewer& v, TeachView& t, render::Overlay& o) {
  const Snapshot& s = v.snap;
  t.candidates = Legend();
  t.magnification = 1;
  if (!s.teach.picked || s.teach.picked->vertex != t.request.pick) return;
  const PickedVertex& p = *s.teach.picked;
  const Vec3& x = p.position;
  point_set(o, 14).vertices.push_back({to_glm(x), glm::vec3(1.0f)});
  if (p.last && p.last->position != x) segment(o.lines, p.last->position, x, kTrail);
  if (!p.collapses.empty()) {
    // The decimation: the vertex's edges and what collapsing each would do, the cheapest bright.
    auto& places = point_set(o, 9);
    for (size_t i = p.collapses.size(); i-- > 0;) {
      const QueuedCollapse& c = p.collapses[i];
      const glm::vec3 tint = i == 0 ? glm::vec3(1.0f) : glm::vec3(0.45f);
      segment(o.lines, c.a, c.b, kEdge * tint);
      segment(o.lines, c.a, c.placement, kPlacement * tint);
      segment(o.lines, c.b, c.placement, kPlacement * tint);
      places.vertices.push_back({to_glm(c.placement), kPlacement * tint});
    }
    point_set(o, 14).vertices.push_back({to_glm(p.collapses.front().placement), kPlacement});
    t.candidates.title = "collapses of its edges: the cheapest bright";
    return;
  }
  if (!p.next) return;
  const VertexExplanation& e = *p.next;
  double nearest = std::numeric_limits<double>::infinity();
  for (int j : e.ring) nearest = std::min(nearest, (s.state.cage->V.at(j) - x).norm());
  t.magnification = t.magnify && e.delta > 0 && std::isfinite(nearest)
                        ? std::max(1.0, kCandidateReach * nearest / (e.delta * std::sqrt(3.0)))
                        : 1.0;
  auto shown = [&](const Candidate& c) { return x + t.magnification * (c.position - x); };
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Candidate& c : e.candidates) {
    lo = std::min(lo, c.total);
    hi = std::max(hi, c.total);
  }
  const double span = hi > lo ? hi - lo : 1.0;
  const Candidate& chosen = e.candidates[e.chosen];
  // The terms of equation 1: from x to the ring's box along each axis, both ways.
  for (int k = 0; k < 3; ++k) {
    Vec3 a = x, b = x;
    a[k] = e.ring_hi[k];
    b[k] = e.ring_lo[k];
    segment(o.lines, x, a, kAxis[k][0]);
    segment(o.lines, x, b, kAxis[k][1]);
  }
  Box box;
  box.center = 0.5 * (e.ring_lo + e.ring_hi);
  box.half = 0.5 * (e.ring_hi - e.ring_lo);
  render::LineData edges;
  render::append_box(box, kBox, nullptr, &edges);
  o.lines.vertices.insert(o.lines.vertices.end(), edges.vertices.begin(), edges.vertices.end());
  auto& ring = point_set(o, 8);
  for (int j : e.ring) {
    const Vec3& q = s.state.cage->V.at(j);
    segment(o.lines, x, q, 0.6f * kRing);
    ring.vertices.push_back({to_glm(q), kRing});
  }
  if (e.attracts) {
    segment(o.lines, x, e.anchor, kAnchor);
    point_set(o, 8).vertices.push_back({to_glm(e.anchor), kAnchor});
  }
  segment(o.lines, x, shown(chosen), kChosen);
  point_set(o, 15).vertices.push_back({to_glm(shown(chosen)), kChosen});
  auto& candidates = point_set(o, 9);
  for (const Candidate& c : e.candidates) {
    const glm::vec3 color =
        refused(c.verdict) ? verdict_color(c.verdict) : render::scale_color((c.total - lo) / span);
    candidates.vertices.push_back({to_glm(shown(c)), color});
  }
  char title[128];
  std::snprintf(title, sizeof title, "candidates of vertex %d: energy%s", p.vertex,
                t.magnification > 1 ? "" : " (true scale)");
  if (t.magnification > 1) {
    std::snprintf(title, sizeof title, "candidates of vertex %d, drawn %.0fx as far: energy",
                  p.vertex, t.magnification);
  }
  t.candidates.title = title;
  t.candidates.lo = lo;
  t.candidates.hi = hi;
  t.candidates.kinds.emplace_back("chosen (ringed)", kChosen);
  for (CandidateVerdict r :
       {CandidateVerdict::TooNear, CandidateVerdict::CrossesModel, CandidateVerdict::Folds}) {
    const long count = std::count_if(e.candidates.begin(), e.candidates.end(),
                                     [&](const Candidate& c) { return c.verdict == r; });
    if (count > 0) {
      t.candidates.kinds.emplace_back(
          std::string("refused: ") + verdict_name(r) + " (" + std::to_string(count) + ")",
          verdict_color(r));
    }
  }
  t.candidates.kinds.emplace_back("ring v_j", kRing);
  t.candidates.kinds.emplace_back("equation 1: ring box, x to its faces", kBox);
  if (e.attracts) t.candidates.kinds.emplace_back("attraction: nearest model point", kAnchor);
}

void build_overlay(const Viewer& v, TeachView& t) {
  const PipelineState& s = v.snap.state;
  render::Overlay o;
  t.marks = Legend();
  char text[160];
  if (t.request.on(Overlay::TreeDepth) && s.tree) {
    render::append_tree_depth(*s.tree, t.tree_depth, &o.boxes, &o.box_edges);
    o.box_opacity = 0.22f;
    std::snprintf(text, sizeof text, "BV tree at depth %d: %zu boxes", t.tree_depth,
                  o.box_edges.vertices.size() / 24);
    t.marks.kinds.emplace_back(text, render::depth_color(t.tree_depth));
  }
  if (t.request.on(Overlay::Voxels) && s.shell_cells) {
    const ShellCells& cells = *s.shell_cells;
    for (const auto& list : {std::make_pair(&cells.near, kNear), {&cells.filled, kFilled}}) {
      for (const auto& c : *list.first) {
        const Vec3 lo = cells.origin + cells.size * Vec3(c[0], c[1], c[2]);
        render::append_cube(lo, cells.size, list.second, &o.boxes, &o.box_edges);
      }
    }
    o.box_opacity = 0.3f;
    t.marks.kinds.emplace_back(
        "shell cells near the model (" + std::to_string(cells.near.size()) + ")", kNear);
    t.marks.kinds.emplace_back(
        "cells filled to close it (" + std::to_string(cells.filled.size()) + ")", kFilled);
  }
  if (t.request.on(Overlay::Collapse) && s.next_collapses && !s.next_collapses->empty()) {
    auto& places = point_set(o, 7);
    const auto& next = *s.next_collapses;
    for (size_t i = next.size(); i-- > 0;) {
      const glm::vec3 tint = i == 0 ? glm::vec3(1.0f) : glm::vec3(0.5f);
      segment(o.lines, next[i].a, next[i].b, kEdge * tint);
      places.vertices.push_back({to_glm(next[i].placement), kPlacement * tint});
    }
    point_set(o, 13).vertices.push_back({to_glm(next.front().placement), kPlacement});
    std::snprintf(text, sizeof text,
                  v.snap.state.model_decimated
                      ? "next collapse (bright): costs %.4g"
                      : "next collapse (bright): adds volume %.4g",
                  next.front().cost);
    t.marks.kinds.emplace_back(text, kEdge);
    std::snprintf(text, sizeof text, "the %zu after it, by the costs queued", next.size() - 1);
    t.marks.kinds.emplace_back(text, 0.5f * kEdge);
    t.marks.kinds.emplace_back("where the new vertex goes", kPlacement);
  }
  build_pick(v, t, o);
  t.overlay = std::move(o);
}

std::string build_key(const Viewer& v) {
  const Snapshot& s = v.snap;
  const TeachView& t = v.teach;
  std::string key = std::to_string(s.model_id) + ":" + std::to_string(s.revision) + ":" +
                    std::to_string(t.request.pick) + ":" + std::to_string(s.teach.request.pick) +
                    ":" + std::to_string(t.tree_depth) + ":" + std::to_string(t.magnify) + ":";
  for (int i = 0; i < kOverlayCount; ++i) {
    key += t.request.overlays[i] ? '1' : '0';
    key += s.teach.request.overlays[i] ? '1' : '0';
  }
  return key;
}

uint64_t post_teach(Viewer& v) {
  Request r;
  r.kind = Request::Kind::Teach;
  r.teach = v.teach.request;
  return post(v, r);
}

ScreenView screen_view(const Viewer& v) {
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  return ScreenView::of(v.camera, size.x, size.y);
}

void draw_bar(const Legend& legend, bool scale) {
  if (!legend.title.empty()) ImGui::TextUnformatted(legend.title.c_str());
  if (scale) {
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const float width = 220, height = 12;
    constexpr int kSteps = 16;
    for (int i = 0; i < kSteps; ++i) {
      const glm::vec3 a = render::scale_color(i / double(kSteps));
      const glm::vec3 b = render::scale_color((i + 1) / double(kSteps));
      const ImU32 ca = ImGui::GetColorU32(ImVec4(a.r, a.g, a.b, 1));
      const ImU32 cb = ImGui::GetColorU32(ImVec4(b.r, b.g, b.b, 1));
      draw->AddRectFilledMultiColor(ImVec2(at.x + width * i / kSteps, at.y),
                                    ImVec2(at.x + width * (i + 1) / kSteps, at.y + height), ca, cb,
                                    cb, ca);
    }
    ImGui::Dummy(ImVec2(width, height));
    ImGui::Text("%.4g", legend.lo);
    ImGui::SameLine(width - 40);
    ImGui::Text("%.4g", legend.hi);
  }
  for (const auto& [name, color] : legend.kinds) {
    ImGui::ColorButton(name.c_str(), ImVec4(color.r, color.g, color.b, 1),
                       ImGuiColorEditFlags_NoTooltip, ImVec2(12, 12));
    ImGui::SameLine();
    ImGui::TextUnformatted(name.c_str());
  }
}

}  // namespace

std::string pick_vertex(Viewer& v, int vertex, uint64_t* ticket) {
  TeachView& t = v.teach;
  std::string error;
  const std::shared_ptr<const Mesh>& mesh = v.snap.state.cage;
  const int n = mesh ? static_cast<int>(mesh->V.size()) : 0;
  if (vertex >= 0 && !mesh) {
    error = "pick: the " + std::string(stage_name(v.snap.state.stage)) +
            " state has no net or cage yet (run to the net)";
  } else if (vertex >= n) {
    error = "pick: vertex " + std::to_string(vertex) + " is out of range: the " +
            stage_name(v.snap.state.stage) + " mesh has " + std::to_string(n) + " vertices (0 to " +
            std::to_string(n - 1) + ")";
  }
  if (!error.empty()) {
    set_status(v, error, true);
    return error;
  }
  t.request.pick = vertex;
  if (vertex >= 0) {
    t.pick_position = mesh->V[vertex];
    t.pick_mesh_size = mesh->V.size();
    set_status(v, "picked vertex " + std::to_string(vertex), false);
  }
  const uint64_t posted = post_teach(v);
  if (ticket) *ticket = posted;
  return "";
}

uint64_t set_overlay(Viewer& v, Overlay overlay, bool on, int depth) {
  v.teach.request.overlays[static_cast<int>(overlay)] = on;
  if (depth >= 0) v.teach.tree_depth = depth;
  return post_teach(v);
}

void update_teach_view(Viewer& v) {
  TeachView& t = v.teach;
  const std::shared_ptr<const Mesh>& mesh = v.snap.state.cage;
  // The picked vertex follows its index while the mesh keeps its vertices (the contraction, the
  // settle, the history), and the nearest vertex when the mesh changes (the decimation).
  if (t.request.pick >= 0 && mesh && !mesh->V.empty()) {
    if (mesh->V.size() != t.pick_mesh_size) {
      int nearest = 0;
      double best = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < mesh->V.size(); ++i) {
        const double d = (mesh->V[i] - t.pick_position).squaredNorm();
        if (d < best) {
          best = d;
          nearest = static_cast<int>(i);
        }
      }
      t.request.pick = nearest;
      t.pick_mesh_size = mesh->V.size();
      post_teach(v);
    }
    t.pick_position = mesh->V[t.request.pick];
  }
  const std::string key = build_key(v);
  if (key == t.built_key) return;
  t.built_key = key;
  build_colors(v, t);
  build_overlay(v, t);
  v.renderer->set_overlay(t.overlay);
}

render::Scene shown_scene(const Viewer& v) {
  render::Scene scene = v.scene;
  if (v.teach.cage_colors.empty()) return scene;
  for (render::Layer l : {render::Layer::Cage, render::Layer::Net}) {
    if (l == render::Layer::Net && v.snap.state.net != v.snap.state.cage) continue;
    render::LayerStyle& style = scene[l];
    style.color = glm::vec3(1.0f);  // the colour map as it is
    style.opacity = std::max(style.opacity, 0.6f);
    style.wire_color = glm::vec3(0.22f);
    style.points = true;
    style.point_size = std::max(style.point_size, 6.0f);
  }
  return scene;
}

void frame_pick(Viewer& v) {
  const Snapshot& s = v.snap;
  if (!s.teach.picked) return;
  const PickedVertex& p = *s.teach.picked;
  Aabb box;
  box.extend(p.position);
  if (p.next) {
    box.extend(p.next->ring_lo);
    box.extend(p.next->ring_hi);
  }
  for (const QueuedCollapse& c : p.collapses) {
    box.extend(c.a);
    box.extend(c.b);
  }
  const Vec3 pad = Vec3::Constant(0.25 * std::max(box.diagonal(), 1e-3 * s.diagonal));
  box.extend(box.min - pad);
  box.extend(box.max + pad);
  v.camera.frame(box, v.height > 0 ? static_cast<float>(v.width) / v.height : 1.0f);
}

void handle_pick_input(Viewer& v) {
  TeachView& t = v.teach;
  ImGuiIO& io = ImGui::GetIO();
  if (v.deform.enabled) {
    t.pressed = false;
    return;
  }
  if (ImGui::IsMouseClicked(0) && !io.WantCaptureMouse) {
    t.pressed = true;
    t.press_x = io.MousePos.x;
    t.press_y = io.MousePos.y;
  }
  if (!ImGui::IsMouseReleased(0) || !t.pressed) return;
  t.pressed = false;
  const float dx = io.MousePos.x - t.press_x, dy = io.MousePos.y - t.press_y;
  if (dx * dx + dy * dy > kClickSlop * kClickSlop) return;  // a drag: the camera orbited
  const std::shared_ptr<const Mesh>& mesh = v.snap.state.cage;
  if (!mesh) return;
  const int near =
      pick_nearest(screen_view(v), mesh->V, glm::vec2(io.MousePos.x, io.MousePos.y), kPickRadius);
  if (near >= 0 || t.request.pick >= 0) pick_vertex(v, near);
}

std::string overlay_screen_rect(const Viewer& v, bool mesh) {
  const ScreenView view =
      ScreenView::of(v.camera, static_cast<float>(v.width), static_cast<float>(v.height));
  float x0 = std::numeric_limits<float>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  auto add = [&](const glm::vec3& p) {
    glm::vec2 s;
    if (!view.project(Vec3(p.x, p.y, p.z), s)) return;
    x0 = std::min(x0, s.x);
    y0 = std::min(y0, s.y);
    x1 = std::max(x1, s.x);
    y1 = std::max(y1, s.y);
  };
  const render::Overlay& o = v.teach.overlay;
  for (const auto& p : o.boxes.vertices) add(p.position);
  for (const auto& p : o.box_edges.vertices) add(p.position);
  for (const auto& p : o.lines.vertices) add(p.position);
  for (const auto& set : o.points) {
    for (const auto& p : set.vertices) add(p.position);
  }
  if (mesh && v.snap.state.cage) {
    for (const Vec3& p : v.snap.state.cage->V) add(to_glm(p));
  }
  if (x0 > x1) return "none";
  const auto clamp = [](float x, int limit) {
    return static_cast<int>(std::clamp(x, 0.0f, static_cast<float>(limit)));
  };
  constexpr float kPad = 12;  // the points' radius and the lines' width
  char text[96];
  std::snprintf(text, sizeof text, "%d,%d-%d,%d", clamp(x0 - kPad, v.width),
                clamp(y0 - kPad, v.height), clamp(x1 + kPad, v.width), clamp(y1 + kPad, v.height));
  return text;
}

void draw_legend(Viewer& v) {
  const TeachView& t = v.teach;
  if (t.legend.title.empty() && t.candidates.title.empty() && t.marks.kinds.empty()) return;
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(kLeftWidth + 10, display.y - 40), ImGuiCond_Always, ImVec2(0, 1));
  ImGui::SetNextWindowBgAlpha(0.7f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoNav |
                                 ImGuiWindowFlags_NoFocusOnAppearing |
                                 ImGuiWindowFlags_AlwaysAutoResize;
  (void)kRightWidth;
  if (ImGui::Begin("##legend", nullptr, flags)) {
    if (!t.legend.title.empty()) draw_bar(t.legend, t.legend.kinds.empty());
    if (!t.legend.title.empty() && !t.candidates.title.empty()) ImGui::Separator();
    if (!t.candidates.title.empty()) draw_bar(t.candidates, t.candidates.hi > t.candidates.lo);
    if (!t.marks.kinds.empty()) {
      if (!t.legend.title.empty() || !t.candidates.title.empty()) ImGui::Separator();
      draw_bar(t.marks, false);
    }
  }
  ImGui::End();
}

void vertex_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Vertex", ImGuiTreeNodeFlags_DefaultOpen)) return;
  TeachView& t = v.teach;
  if (t.request.pick < 0) {
    ImGui::TextDisabled("click a vertex of the net or cage to see why it moves");
    return;
  }
  ImGui::Text("vertex %d", t.request.pick);
  ImGui::SameLine();
  if (ImGui::SmallButton("unpick")) pick_vertex(v, -1);
  ImGui::SameLine();
  if (ImGui::SmallButton("zoom to it")) frame_pick(v);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Frame the camera on the vertex and its ring (Z).");
  ImGui::SameLine();
  if (ImGui::Checkbox("magnify", &t.magnify)) t.built_key.clear();
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "Draw the candidates further out than delta, inside the ring, so that they can be told "
        "apart; the legend says how much further.");
  }
  const Snapshot& s = v.snap;
  if (!s.teach.picked || s.teach.picked->vertex != t.request.pick) {
    ImGui::TextDisabled("(not in this state's mesh)");
    return;
  }
  const PickedVertex& p = *s.teach.picked;
  const double d = s.diagonal > 0 ? s.diagonal : 1.0;
  if (!p.last_outcome.empty()) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored(ImVec4(0.55f, 0.8f, 1.0f, 1.0f), "last iteration: %s",
                       p.last_outcome.c_str());
    ImGui::PopTextWrapPos();
  }
  if (!p.collapses.empty()) {
    ImGui::TextUnformatted("collapses of its edges (volume added):");
    for (size_t i = 0; i < p.collapses.size() && i < 8; ++i) {
      const QueuedCollapse& c = p.collapses[i];
      ImGui::Text("  %.4g  to (%.3f, %.3f, %.3f)", c.cost, c.placement.x(), c.placement.y(),
                  c.placement.z());
    }
  }
  if (!p.next) {
    if (p.collapses.empty()) ImGui::TextDisabled("no contraction goes on from this state");
    return;
  }
  const VertexExplanation& e = *p.next;
  const Candidate& chosen = e.candidates[e.chosen];
  ImGui::Text("next iteration: delta %.3g%% of the diagonal", 100 * e.delta / d);
  ImGui::Text("moves %s%s, E %.5g -> %.5g", direction_label(chosen).c_str(),
              e.waiting ? " (waits: undone before)" : "", e.candidates[26].total, chosen.total);
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_BordersInnerV;
  if (ImGui::BeginTable("candidates", 5, flags, ImVec2(0, 230))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("d");
    ImGui::TableSetupColumn("spring");
    ImGui::TableSetupColumn("attract");
    ImGui::TableSetupColumn("total");
    ImGui::TableSetupColumn("verdict");
    ImGui::TableHeadersRow();
    std::vector<const Candidate*> order;
    for (const Candidate& c : e.candidates) order.push_back(&c);
    std::stable_sort(order.begin(), order.end(),
                     [](const Candidate* a, const Candidate* b) { return a->total < b->total; });
    for (const Candidate* c : order) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(direction_label(*c).c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%.5g", c->spring);
      ImGui::TableNextColumn();
      ImGui::Text("%.5g", c->attraction);
      ImGui::TableNextColumn();
      ImGui::Text("%.6g", c->total);
      ImGui::TableNextColumn();
      const glm::vec3 color =
          c->verdict == CandidateVerdict::Passes ? glm::vec3(0.75f) : verdict_color(c->verdict);
      const char* name = verdict_name(c->verdict);
      if (c->verdict == CandidateVerdict::Passes && !c->improves) name = "passes (no gain)";
      ImGui::TextColored(ImVec4(color.r, color.g, color.b, 1), "%s", name);
    }
    ImGui::EndTable();
  }
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip(
        "The 27 positions at delta, lowest total first: spring = equation 1 (alpha times the "
        "squared distances from x to the faces of its ring's box), attract = beta d^2 toward "
        "the nearest model point. Only those that lower the total are tried, lowest first; the "
        "first that passes the collision test is chosen.");
  }
}

}  // namespace autocage::app
