// The renderer: per-layer GPU geometry uploaded only when its data changes, and a fixed frame of
// three passes so translucency needs no sorting:
//   1. opaque surfaces, pushed back a little (polygon offset) so their own wires stay on top;
//   2. lines and points, opaque, depth-tested and depth-written;
//   3. translucent surfaces, blended over it all with depth writes off: the model hides what is
//      behind it, and the back half of a cage shows through its front half.
// With Scene::msaa the frame is drawn into a 4x multisample framebuffer and resolved with a blit
// into whichever framebuffer was bound when draw() was called.
//
// Pass 1 is kept: while the contraction plays only the translucent cage changes, and on a software
// rasteriser (llvmpipe) the dense opaque model is most of a frame. Once two frames in a row had the
// same pass-1 inputs (camera, size, the opaque layers' styles and data), pass 1 is copied into a
// second multisample framebuffer, and later frames with those inputs copy it back (colour and
// depth, sample for sample) instead of drawing it. Passes 2 and 3 then draw over exactly what they
// would have drawn over, so the image is the same.
//
// The finished frame is kept too (resolved, single-sampled): between two iterations of a playing
// contraction nothing in the 3D view moves, and a frame whose inputs all equal the last one's is
// that copy. Both caches only apply to the multisample path, where the renderer owns the buffers.
//
// A new iteration changes only the cage, which is not in pass 1, so most of the kept frame is still
// right: outside the screen rectangle that holds the old and the new cage (their boxes projected,
// widened by the line width and point size) the new frame has the same pixels as the kept one.
// Such a frame restores pass 1, draws passes 2 and 3 (scissored) and resolves only inside that
// rectangle, into the kept frame, which is then copied out whole. On a
// software rasteriser restoring and resolving the whole multisample buffer was most of the work of
// the frames that show a new contraction state.
//
// The overlay (overlay.h) is one more slot beside the layers: its boxes are drawn with the
// translucent surfaces and their edges with the lines, and its marks last, with depth testing off,
// so nothing hides them; the caches track it as a layer outside pass 1. render_image draws the
// same frame offscreen, in tiles whose projections each narrow the image's to their part of it.
#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>

#include "core/errors.h"
#include "render/gl.h"  // first: glad must precede any other GL header
#include "render/shaders.h"
#include "render/vertex_data.h"

namespace autocage::render {

namespace {

constexpr int kWantedSamples = 4;

struct GpuSurface {
  gl::VertexArray vao;
  gl::Buffer vertices, indices;
  GLsizei count = 0;
  bool indexed = false;

  explicit operator bool() const { return count > 0; }
  void draw() const {
    vao.bind();
    if (indexed) {
      glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
    } else {
      glDrawArrays(GL_TRIANGLES, 0, count);
    }
  }
};

struct GpuLines {
  gl::VertexArray vao;
  gl::Buffer vertices, indices;
  GLsizei vertex_count = 0, index_count = 0;

  explicit operator bool() const { return vertex_count > 0; }
  void draw_lines() const {
    vao.bind();
    if (index_count > 0) {
      glDrawElements(GL_LINES, index_count, GL_UNSIGNED_INT, nullptr);
    } else {
      glDrawArrays(GL_LINES, 0, vertex_count);
    }
  }
  void draw_points() const {
    vao.bind();
    glDrawArrays(GL_POINTS, 0, vertex_count);
  }
};

void float_attribute(GLuint index, int components, size_t stride, size_t offset) {
  glEnableVertexAttribArray(index);
  glVertexAttribPointer(index, components, GL_FLOAT, GL_FALSE, static_cast<GLsizei>(stride),
                        reinterpret_cast<const void*>(offset));
}

GpuSurface upload(const SurfaceData& data) {
  GpuSurface gpu;
  if (data.vertices.empty()) return gpu;
  gpu.vao = gl::VertexArray::create();
  gpu.vao.bind();
  gpu.vertices = gl::Buffer(GL_ARRAY_BUFFER, data.vertices.data(),
                            data.vertices.size() * sizeof(SurfaceVertex));
  float_attribute(0, 3, sizeof(SurfaceVertex), offsetof(SurfaceVertex, position));
  float_attribute(1, 3, sizeof(SurfaceVertex), offsetof(SurfaceVertex, normal));
  float_attribute(2, 3, sizeof(SurfaceVertex), offsetof(SurfaceVertex, color));
  if (!data.indices.empty()) {
    gpu.indices = gl::Buffer(GL_ELEMENT_ARRAY_BUFFER, data.indices.data(),
                             data.indices.size() * sizeof(uint32_t));
    gpu.indexed = true;
    gpu.count = static_cast<GLsizei>(data.indices.size());
  } else {
    gpu.count = static_cast<GLsizei>(data.vertices.size());
  }
  glBindVertexArray(0);
  return gpu;
}

GpuLines upload(const LineData& data) {
  GpuLines gpu;
  if (data.vertices.empty()) return gpu;
  gpu.vao = gl::VertexArray::create();
  gpu.vao.bind();
  gpu.vertices =
      gl::Buffer(GL_ARRAY_BUFFER, data.vertices.data(), data.vertices.size() * sizeof(LineVertex));
  float_attribute(0, 3, sizeof(LineVertex), offsetof(LineVertex, position));
  float_attribute(1, 3, sizeof(LineVertex), offsetof(LineVertex, color));
  if (!data.indices.empty()) {
    gpu.indices = gl::Buffer(GL_ELEMENT_ARRAY_BUFFER, data.indices.data(),
                             data.indices.size() * sizeof(uint32_t));
  }
  gpu.vertex_count = static_cast<GLsizei>(data.vertices.size());
  gpu.index_count = static_cast<GLsizei>(data.indices.size());
  glBindVertexArray(0);
  return gpu;
}

bool same_box(const Box& a, const Box& b) {
  return a.center == b.center && a.axes == b.axes && a.half == b.half;
}

/// Pixels of a frame, [x0, x1) x [y0, y1) with y up as in glScissor. `full`: somewhere the
/// rectangle could not be bounded (a corner behind the eye), so the whole frame.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool full = false;

  bool empty() const { return !full && (x1 <= x0 || y1 <= y0); }
  void add(const PixelRect& o) {
    if (o.full) full = true;
    if (full || o.empty()) return;
    if (empty()) {
      *this = o;
      return;
    }
    x0 = std::min(x0, o.x0);
    y0 = std::min(y0, o.y0);
    x1 = std::max(x1, o.x1);
    y1 = std::max(y1, o.y1);
  }
};

// Where the box [lo, hi] can land on screen, widened by `pad` pixels and clipped to the frame.
// With every corner in front of the eye the projection of the box lies in the hull of the
// projected corners.
PixelRect screen_rect(const glm::vec3& lo, const glm::vec3& hi, const glm::mat4& view_projection,
                      int width, int height, int pad) {
  PixelRect rect;
  if (lo.x > hi.x) return rect;  // nothing there
  float min_x = std::numeric_limits<float>::max(), min_y = min_x;
  float max_x = -min_x, max_y = -min_x;
  for (int i = 0; i < 8; ++i) {
    const glm::vec4 corner(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z, 1.0f);
    const glm::vec4 clip = view_projection * corner;
    if (!(clip.w > 1e-6f)) {
      rect.full = true;
      return rect;
    }
    const float x = (clip.x / clip.w * 0.5f + 0.5f) * static_cast<float>(width);
    const float y = (clip.y / clip.w * 0.5f + 0.5f) * static_cast<float>(height);
    min_x = std::min(min_x, x);
    max_x = std::max(max_x, x);
    min_y = std::min(min_y, y);
    max_y = std::max(max_y, y);
  }
  const auto clamp = [](float value, int limit) {
    return static_cast<int>(std::clamp(value, -1.0f, static_cast<float>(limit) + 1.0f));
  };
  rect.x0 = std::max(0, clamp(std::floor(min_x), width) - pad);
  rect.y0 = std::max(0, clamp(std::floor(min_y), height) - pad);
  rect.x1 = std::min(width, clamp(std::ceil(max_x), width) + pad);
  rect.y1 = std::min(height, clamp(std::ceil(max_y), height) + pad);
  return rect;
}

/// Everything pass 1 (the opaque surfaces) depends on; equal inputs give an equal pass 1.
struct OpaqueKey {
  glm::mat4 view{0.0f}, projection{0.0f};
  int width = 0, height = 0, samples = 0;
  glm::vec3 background{0.0f};
  bool lighting = false;
  std::array<bool, kLayerCount> drawn{};       // the layer is in pass 1
  std::array<glm::vec3, kLayerCount> color{};  // its colour (only meaningful when drawn)
  std::array<uint64_t, kLayerCount> data{};    // its upload generation (idem)

  bool operator==(const OpaqueKey& o) const {
    if (view != o.view || projection != o.projection || width != o.width || height != o.height ||
        samples != o.samples || background != o.background || lighting != o.lighting ||
        drawn != o.drawn) {
      return false;
    }
    for (int i = 0; i < kLayerCount; ++i) {
      if (drawn[i] && (color[i] != o.color[i] || data[i] != o.data[i])) return false;
    }
    return true;
  }
};

// Every field of a style and a scene (the static_asserts catch a field added without a compare).
bool same_style(const LayerStyle& a, const LayerStyle& b) {
  static_assert(sizeof(LayerStyle) == 44, "compare the new LayerStyle field here");
  return a.visible == b.visible && a.color == b.color && a.opacity == b.opacity &&
         a.solid == b.solid && a.wire == b.wire && a.wire_color == b.wire_color &&
         a.points == b.points && a.point_size == b.point_size;
}

bool same_scene(const Scene& a, const Scene& b) {
  static_assert(sizeof(Scene) == kLayerCount * sizeof(LayerStyle) + 28,
                "compare the new Scene field here");
  for (int i = 0; i < kLayerCount; ++i) {
    if (!same_style(a.layers[i], b.layers[i])) return false;
  }
  return a.background == b.background && a.lighting == b.lighting && a.line_width == b.line_width &&
         a.msaa == b.msaa && a.pixel_scale == b.pixel_scale;
}

// The layers' slots, and one more for the overlay: what the frame caches track.
constexpr int kOverlaySlot = kLayerCount;
constexpr int kSlots = kLayerCount + 1;

/// Everything a whole frame depends on.
struct FrameKey {
  Scene scene;
  glm::mat4 view{0.0f}, projection{0.0f};
  int width = 0, height = 0, samples = 0;
  std::array<uint64_t, kSlots> data{};  // upload generations of every layer and the overlay

  // Everything but the layers' data.
  bool same_view(const FrameKey& o) const {
    return same_scene(scene, o.scene) && view == o.view && projection == o.projection &&
           width == o.width && height == o.height && samples == o.samples;
  }
  bool operator==(const FrameKey& o) const { return same_view(o) && data == o.data; }
};

/// One layer's geometry on the GPU. Mesh layers build their edge set on first use: the dense
/// model's wireframe is rarely asked for and costs a sort of all its edges.
struct LayerGpu {
  std::shared_ptr<const Mesh> mesh;  // mesh layers: the source of the lazy edges
  GpuSurface surface;
  GpuLines lines;
  GpuLines colored_points;  // the vertices in their own colours, when the layer has them
  bool lines_ready = false;
  glm::vec3 lo{std::numeric_limits<float>::max()}, hi{-std::numeric_limits<float>::max()};

  bool present() const { return bool(surface) || bool(lines) || mesh; }
  void extend(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void clear() { *this = LayerGpu(); }
  const GpuLines& edges() {
    if (!lines_ready && mesh) lines = upload(mesh_edges(*mesh));
    lines_ready = true;
    return lines;
  }
  const GpuLines& points() { return colored_points ? colored_points : edges(); }
};

/// The overlay on the GPU: boxes and their edges in the layer slot's surface and lines, the marks
/// on top.
struct OverlayGpu {
  GpuLines lines;
  std::vector<std::pair<float, GpuLines>> points;  // size, vertices
  float box_opacity = 0.3f;
};

glm::vec3 to_glm(const Vec3& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

// The projection that draws the tile [x0, x0 + w) x [y0, y0 + h) (pixels, y up) of a `width` x
// `height` image made with `projection`: its clip space scaled and moved so the tile fills it.
glm::mat4 tile_projection(const glm::mat4& projection, int width, int height, int x0, int y0, int w,
                          int h) {
  const float sx = static_cast<float>(width) / w, sy = static_cast<float>(height) / h;
  const float cx = (2.0f * x0 + w) / width - 1.0f, cy = (2.0f * y0 + h) / height - 1.0f;
  glm::mat4 m(1.0f);
  m[0][0] = sx;
  m[1][1] = sy;
  m[3][0] = -cx * sx;
  m[3][1] = -cy * sy;
  return m * projection;
}

}  // namespace

struct Renderer::Impl {
  gl::Program surface_program, line_program, point_program;
  std::array<LayerGpu, kSlots> layers;        // [kOverlaySlot]: the overlay's boxes
  std::array<uint64_t, kSlots> generation{};  // bumped by every upload of the slot
  OverlayGpu overlay;
  gl::Framebuffer msaa;
  gl::Framebuffer opaque;  // pass 1 of the frame described by opaque_key (see the top)
  bool opaque_valid = false;
  OpaqueKey opaque_key, last_key;  // last_key: the previous frame's, to see the inputs settle
  gl::Framebuffer frame;           // the last resolved frame, described by frame_key
  bool frame_valid = false;
  FrameKey frame_key;
  OpaqueKey frame_opaque;                     // the pass 1 under it
  std::array<PixelRect, kSlots> frame_rects;  // where each slot's data lay in it
  int max_samples = 0;
  float line_width_range[2] = {1, 1};
  size_t uploads = 0;

  // What the layers were built from, to skip unchanged data.
  std::shared_ptr<const Mesh> model;
  std::optional<Box> bv;
  const BvTree* tree = nullptr;
  std::shared_ptr<const BvTree> tree_owner;  // keeps the pointer above from being reused
  std::shared_ptr<const Mesh> hull, shell, net, state_cage, cage_override;
  std::vector<glm::vec3> cage_colors;  // for state_cage's vertices; empty: the layer's colour

  LayerGpu& layer(Layer l) { return layers[static_cast<int>(l)]; }

  // Empties a slot before new data goes in.
  LayerGpu& replace(int slot) {
    LayerGpu& gpu = layers[slot];
    gpu.clear();
    ++generation[slot];
    ++uploads;
    return gpu;
  }
  LayerGpu& replace(Layer l) { return replace(static_cast<int>(l)); }

  void upload_mesh(Layer l, std::shared_ptr<const Mesh> mesh, bool smooth,
                   const std::vector<glm::vec3>* colors = nullptr) {
    LayerGpu& gpu = replace(l);
    if (!mesh || mesh->empty()) return;
    if (colors && colors->size() == mesh->V.size()) {
      gpu.surface = upload(faceted_surface(*mesh, *colors));
      LineData points;
      points.vertices.reserve(mesh->V.size());
      for (size_t i = 0; i < mesh->V.size(); ++i) {
        points.vertices.push_back({to_glm(mesh->V[i]), (*colors)[i]});
      }
      gpu.colored_points = upload(points);
    } else {
      gpu.surface = upload(smooth ? smooth_surface(*mesh) : faceted_surface(*mesh));
    }
    for (const Vec3& p : mesh->V) gpu.extend(to_glm(p));
    gpu.mesh = std::move(mesh);
  }

  // The cage layer, and the net layer while the net is the cage (at the net stage): both show the
  // cage's colours.
  void upload_cage() {
    const bool own = !cage_override;
    upload_mesh(Layer::Cage, own ? state_cage : cage_override, false, own ? &cage_colors : nullptr);
  }
  void upload_net() {
    upload_mesh(Layer::Net, net, false, net == state_cage ? &cage_colors : nullptr);
  }

  bool in_opaque_pass(const Scene& scene, Layer l) {
    const LayerStyle& s = scene[l];
    return s.visible && s.solid && s.opacity >= 1.0f && bool(layer(l).surface);
  }
  OpaqueKey opaque_inputs(const Scene& scene, const glm::mat4& view, const glm::mat4& projection,
                          int width, int height, int samples);
  std::optional<FrameKey> frame_inputs(const Scene& scene, const glm::mat4& view,
                                       const glm::mat4& projection, int width, int height) const;
  void draw_surfaces(const Scene& scene, const glm::mat4& view, const glm::mat4& projection,
                     bool translucent);
  void draw_layers(const Scene& scene, const glm::mat4& view, const glm::mat4& projection,
                   bool opaque_done);
  void draw_overlay_marks(const Scene& scene, const glm::mat4& view, const glm::mat4& projection);
  void draw_frame(const Scene& scene, const glm::mat4& view, const glm::mat4& projection, int width,
                  int height);
};

OpaqueKey Renderer::Impl::opaque_inputs(const Scene& scene, const glm::mat4& view,
                                        const glm::mat4& projection, int width, int height,
                                        int samples) {
  OpaqueKey key;
  key.view = view;
  key.projection = projection;
  key.width = width;
  key.height = height;
  key.samples = samples;
  key.background = scene.background;
  key.lighting = scene.lighting;
  for (int i = 0; i < kLayerCount; ++i) {
    const Layer l = static_cast<Layer>(i);
    key.drawn[i] = in_opaque_pass(scene, l);
    key.color[i] = scene[l].color;
    key.data[i] = generation[i];
  }
  return key;
}

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
  auto program = [](const char* name, const char* vertex, const char* fragment) {
    return gl::Program(name, find_shader(vertex), find_shader(fragment));
  };
  impl_->surface_program = program("surface", "surface.vert", "surface.frag");
  impl_->line_program = program("line", "line.vert", "line.frag");
  impl_->point_program = program("point", "line.vert", "point.frag");
  glGetIntegerv(GL_MAX_SAMPLES, &impl_->max_samples);
  glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, impl_->line_width_range);
}

Renderer::~Renderer() = default;

void Renderer::set_model(const Mesh& model) {
  Impl& m = *impl_;
  if (m.model && m.model->V == model.V && m.model->F == model.F) return;
  m.model = std::make_shared<const Mesh>(model);
  m.upload_mesh(Layer::Model, m.model, true);
}

void Renderer::set_state(const PipelineState& state, const std::vector<glm::vec3>* cage_colors) {
  Impl& m = *impl_;
  std::optional<Box> bv;
  if (state.stage >= Stage::Bv) bv = state.bv;
  if (bv.has_value() != m.bv.has_value() || (bv && !same_box(*bv, *m.bv))) {
    m.bv = bv;
    LayerGpu& gpu = m.replace(Layer::Bv);
    if (bv) {
      SurfaceData surface;
      LineData lines;
      append_box(*bv, glm::vec3(1.0f), &surface, &lines);
      gpu.surface = upload(surface);
      gpu.lines = upload(lines);
      gpu.lines_ready = true;
      for (const SurfaceVertex& p : surface.vertices) gpu.extend(p.position);
      for (const LineVertex& p : lines.vertices) gpu.extend(p.position);
    }
  }
  if (state.tree.get() != m.tree) {
    m.tree = state.tree.get();
    m.tree_owner = state.tree;
    LayerGpu& gpu = m.replace(Layer::Tree);
    if (state.tree) {
      SurfaceData surface;
      LineData lines;
      append_tree_leaves(*state.tree, &surface, &lines);
      gpu.surface = upload(surface);
      gpu.lines = upload(lines);
      gpu.lines_ready = true;
      for (const SurfaceVertex& p : surface.vertices) gpu.extend(p.position);
      for (const LineVertex& p : lines.vertices) gpu.extend(p.position);
    }
  }
  if (state.hull != m.hull) {
    m.hull = state.hull;
    m.upload_mesh(Layer::Hull, m.hull, false);
  }
  if (state.shell != m.shell) {
    m.shell = state.shell;
    m.upload_mesh(Layer::Shell, m.shell, false);
  }
  static const std::vector<glm::vec3> kNone;
  const std::vector<glm::vec3>& colors = cage_colors ? *cage_colors : kNone;
  const bool recolor = colors != m.cage_colors;
  if (recolor) m.cage_colors = colors;
  const bool net_changed = state.net != m.net, cage_changed = state.cage != m.state_cage;
  const bool net_was_cage = m.net == m.state_cage;
  m.net = state.net;
  m.state_cage = state.cage;
  const bool net_is_cage = m.net == m.state_cage;
  // The net shows the cage's colours while it is the cage.
  if (net_changed || (recolor && net_is_cage) ||
      (net_was_cage != net_is_cage && !m.cage_colors.empty())) {
    m.upload_net();
  }
  if ((cage_changed || recolor) && !m.cage_override) m.upload_cage();
}

void Renderer::set_cage_override(const Mesh* cage) {
  Impl& m = *impl_;
  if (!cage && !m.cage_override) return;
  m.cage_override = cage ? std::make_shared<const Mesh>(*cage) : nullptr;
  m.upload_cage();
}

void Renderer::set_overlay(const Overlay& overlay) {
  Impl& m = *impl_;
  LayerGpu& gpu = m.replace(kOverlaySlot);
  m.overlay = OverlayGpu();
  if (overlay.empty()) return;
  gpu.surface = upload(overlay.boxes);
  gpu.lines = upload(overlay.box_edges);
  gpu.lines_ready = true;
  m.overlay.box_opacity = overlay.box_opacity;
  m.overlay.lines = upload(overlay.lines);
  for (const Overlay::Points& p : overlay.points) {
    if (p.vertices.empty()) continue;
    LineData data;
    data.vertices = p.vertices;
    m.overlay.points.emplace_back(p.size, upload(data));
  }
  for (const SurfaceVertex& p : overlay.boxes.vertices) gpu.extend(p.position);
  for (const LineVertex& p : overlay.box_edges.vertices) gpu.extend(p.position);
  for (const LineVertex& p : overlay.lines.vertices) gpu.extend(p.position);
  for (const Overlay::Points& set : overlay.points) {
    for (const LineVertex& p : set.vertices) gpu.extend(p.position);
  }
}

size_t Renderer::upload_count() const { return impl_->uploads; }

void Renderer::Impl::draw_surfaces(const Scene& scene, const glm::mat4& view,
                                   const glm::mat4& projection, bool translucent) {
  surface_program.use();
  surface_program.set("u_view", view);
  surface_program.set("u_projection", projection);
  surface_program.set("u_lighting", scene.lighting);
  for (int i = 0; i < kLayerCount; ++i) {
    const Layer l = static_cast<Layer>(i);
    const LayerStyle& s = scene[l];
    if (!translucent && !in_opaque_pass(scene, l)) continue;
    if (translucent && (!s.visible || !s.solid || s.opacity >= 1.0f || s.opacity <= 0)) continue;
    if (!layer(l).surface) continue;
    surface_program.set("u_color", glm::vec4(s.color, std::min(s.opacity, 1.0f)));
    layer(l).surface.draw();
  }
  // The overlay's boxes go with the translucent surfaces.
  if (translucent && layers[kOverlaySlot].surface) {
    surface_program.set("u_color", glm::vec4(glm::vec3(1.0f), overlay.box_opacity));
    layers[kOverlaySlot].surface.draw();
  }
}

void Renderer::Impl::draw_layers(const Scene& scene, const glm::mat4& view,
                                 const glm::mat4& projection, bool opaque_done) {
  // Which layers have something to draw, and how their lines are tinted: the tree keeps its
  // depth palette (tinted by its colour), the others take their wire colour.
  auto shown = [&](Layer l) { return scene[l].visible && layer(l).present(); };
  auto line_tint = [&](Layer l) { return l == Layer::Tree ? scene[l].color : scene[l].wire_color; };
  auto draws_lines = [&](Layer l) {
    const LayerStyle& s = scene[l];
    // A box with neither faces nor wires asked for still shows its edges: it has nothing else.
    const bool box = l == Layer::Bv || l == Layer::Tree;
    return s.wire || (box && !s.solid);
  };
  auto draw_surfaces = [&](bool translucent) {
    this->draw_surfaces(scene, view, projection, translucent);
  };

  // 1. Opaque surfaces (unless they were copied in already).
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  if (!opaque_done) draw_surfaces(false);

  // 2. Lines and points (and the overlay's box edges).
  const float width =
      std::clamp(scene.line_width * scene.pixel_scale, line_width_range[0], line_width_range[1]);
  glLineWidth(width);
  line_program.use();
  line_program.set("u_view", view);
  line_program.set("u_projection", projection);
  line_program.set("u_point_size", 1.0f);
  for (int i = 0; i < kLayerCount; ++i) {
    const Layer l = static_cast<Layer>(i);
    if (!shown(l) || !draws_lines(l)) continue;
    const GpuLines& edges = layer(l).edges();
    if (!edges) continue;
    line_program.set("u_color", glm::vec4(line_tint(l), 1.0f));
    edges.draw_lines();
  }
  if (layers[kOverlaySlot].lines) {
    line_program.set("u_color", glm::vec4(1.0f));
    layers[kOverlaySlot].lines.draw_lines();
  }
  glEnable(GL_PROGRAM_POINT_SIZE);
  point_program.use();
  point_program.set("u_view", view);
  point_program.set("u_projection", projection);
  for (int i = 0; i < kLayerCount; ++i) {
    const Layer l = static_cast<Layer>(i);
    const LayerStyle& s = scene[l];
    if (!shown(l) || !s.points) continue;
    const GpuLines& points = layer(l).points();
    if (!points) continue;
    point_program.set("u_point_size", std::max(s.point_size * scene.pixel_scale, 1.0f));
    point_program.set("u_color", glm::vec4(s.color, 1.0f));
    points.draw_points();
  }
  glDisable(GL_PROGRAM_POINT_SIZE);

  // 3. Translucent surfaces: blended, tested against depth but not writing it. The alpha channel
  // keeps the destination's (opaque) alpha so a read-back image stays opaque.
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  glDepthMask(GL_FALSE);
  draw_surfaces(true);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_POLYGON_OFFSET_FILL);

  // 4. The overlay's marks, over everything.
  draw_overlay_marks(scene, view, projection);
}

void Renderer::Impl::draw_overlay_marks(const Scene& scene, const glm::mat4& view,
                                        const glm::mat4& projection) {
  if (!overlay.lines && overlay.points.empty()) return;
  glDisable(GL_DEPTH_TEST);
  line_program.use();
  line_program.set("u_view", view);
  line_program.set("u_projection", projection);
  line_program.set("u_point_size", 1.0f);
  line_program.set("u_color", glm::vec4(1.0f));
  if (overlay.lines) {
    glLineWidth(std::clamp(2.0f * scene.pixel_scale, line_width_range[0], line_width_range[1]));
    overlay.lines.draw_lines();
  }
  glEnable(GL_PROGRAM_POINT_SIZE);
  point_program.use();
  point_program.set("u_view", view);
  point_program.set("u_projection", projection);
  point_program.set("u_color", glm::vec4(1.0f));
  for (const auto& [size, points] : overlay.points) {
    point_program.set("u_point_size", std::max(size * scene.pixel_scale, 1.0f));
    points.draw_points();
  }
  glDisable(GL_PROGRAM_POINT_SIZE);
  glEnable(GL_DEPTH_TEST);
}

// The inputs of a frame drawn through our multisample buffer; nullopt when it is drawn directly
// (no multisampling, or a target that has samples of its own) and nothing is kept.
std::optional<FrameKey> Renderer::Impl::frame_inputs(const Scene& scene, const glm::mat4& view,
                                                     const glm::mat4& projection, int width,
                                                     int height) const {
  // A target that is multisampled already (a window asked for samples) is drawn into directly:
  // a blit between multisample buffers needs equal sample counts.
  GLint target_samples = 0;
  glGetIntegerv(GL_SAMPLE_BUFFERS, &target_samples);
  const int samples = std::min(kWantedSamples, max_samples);
  if (!scene.msaa || samples <= 1 || target_samples != 0) return std::nullopt;
  FrameKey key;
  key.scene = scene;
  key.view = view;
  key.projection = projection;
  key.width = width;
  key.height = height;
  key.samples = samples;
  key.data = generation;
  return key;
}

bool Renderer::unchanged(const Scene& scene, const Camera& camera, int width, int height) const {
  if (width <= 0 || height <= 0) return false;
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const std::optional<FrameKey> key =
      impl_->frame_inputs(scene, camera.view(), camera.projection(aspect), width, height);
  return key && impl_->frame_valid && *key == impl_->frame_key;
}

void Renderer::draw(const Scene& scene, const Camera& camera, int width, int height) {
  if (width <= 0 || height <= 0) return;
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  impl_->draw_frame(scene, camera.view(), camera.projection(aspect), width, height);
}

void Renderer::Impl::draw_frame(const Scene& scene, const glm::mat4& view,
                                const glm::mat4& projection, int width, int height) {
  Impl& m = *this;
  const GLuint target_draw = gl::bound_draw_framebuffer();
  const GLuint target_read = gl::bound_read_framebuffer();

  const std::optional<FrameKey> inputs = m.frame_inputs(scene, view, projection, width, height);
  const bool resolve = inputs.has_value();
  const int samples = std::min(kWantedSamples, m.max_samples);
  glDisable(GL_SCISSOR_TEST);  // it would clip the blits too
  FrameKey frame_key;
  if (resolve) {
    frame_key = *inputs;
    if (m.frame_valid && frame_key == m.frame_key) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, m.frame.id());
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target_draw);
      glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_READ_FRAMEBUFFER, target_read);
      return;
    }
    if (!m.msaa || m.msaa.width() != width || m.msaa.height() != height ||
        m.msaa.samples() != samples) {
      m.msaa = gl::Framebuffer();  // free the old one first: the new one may be large
      m.msaa = gl::Framebuffer(width, height, samples);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, m.msaa.id());
  }

  glViewport(0, 0, width, height);
  glDisable(GL_CULL_FACE);  // two-sided: open meshes and the inside of a cage are seen
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDisable(GL_BLEND);

  // Only our own multisample framebuffer is cached: its copy has the same format and samples.
  const OpaqueKey key =
      m.opaque_inputs(scene, view, projection, width, height, resolve ? samples : 0);
  const bool reuse = resolve && m.opaque_valid && key == m.opaque_key;
  const bool keep = resolve && !reuse && key == m.last_key;  // settled: worth a copy
  m.last_key = key;

  // Where each slot's data lands now; a point or a wide line reaches past its vertices.
  float reach = std::clamp(scene.line_width * scene.pixel_scale, m.line_width_range[0],
                           m.line_width_range[1]);
  reach = std::max(reach, 2.0f * scene.pixel_scale);  // the overlay's lines
  for (const LayerStyle& style : scene.layers) {
    reach = std::max(reach, style.point_size * scene.pixel_scale);
  }
  for (const auto& points : m.overlay.points) {
    reach = std::max(reach, points.first * scene.pixel_scale);
  }
  const int pad = static_cast<int>(std::ceil(reach / 2)) + 2;
  const glm::mat4 view_projection = projection * view;
  std::array<PixelRect, kSlots> rects;
  for (int i = 0; i < kSlots; ++i) {
    rects[i] = screen_rect(m.layers[i].lo, m.layers[i].hi, view_projection, width, height, pad);
  }
  // The kept frame is right outside `changed` when only slots outside pass 1 changed since.
  PixelRect changed;
  bool partial =
      reuse && m.frame_valid && key == m.frame_opaque && frame_key.same_view(m.frame_key);
  for (int i = 0; partial && i < kSlots; ++i) {
    if (m.generation[i] == m.frame_key.data[i]) continue;
    if (i < kLayerCount && !scene.layers[i].visible) continue;
    changed.add(m.frame_rects[i]);
    changed.add(rects[i]);
  }
  partial = partial && !changed.full;

  // Blits of a rectangle to the same place: with the scissor off, an unscaled copy between equal
  // formats can be a plain memory copy, where a scissored one is drawn sample by sample.
  const PixelRect whole{0, 0, width, height};
  auto copy = [&](GLuint from, GLuint to, const PixelRect& r) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
    glBlitFramebuffer(r.x0, r.y0, r.x1, r.y1, r.x0, r.y0, r.x1, r.y1,
                      GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, m.msaa.id());
  };
  auto blit = [&](GLuint from, GLuint to, const PixelRect& r) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
    glBlitFramebuffer(r.x0, r.y0, r.x1, r.y1, r.x0, r.y0, r.x1, r.y1, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  };

  if (partial) {
    if (!changed.empty()) {
      copy(m.opaque.id(), m.msaa.id(), changed);
      glEnable(GL_SCISSOR_TEST);
      glScissor(changed.x0, changed.y0, changed.x1 - changed.x0, changed.y1 - changed.y0);
      m.draw_layers(scene, view, projection, true);
      glDisable(GL_SCISSOR_TEST);
      blit(m.msaa.id(), m.frame.id(), changed);
    }
    blit(m.frame.id(), target_draw, whole);
    m.frame_key = frame_key;
    m.frame_rects = rects;
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target_draw);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, target_read);
    glBindVertexArray(0);
    glUseProgram(0);
    return;
  }

  if (reuse) {
    copy(m.opaque.id(), m.msaa.id(), whole);
  } else {
    glClearColor(scene.background.r, scene.background.g, scene.background.b, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  if (keep) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    m.draw_surfaces(scene, view, projection, false);
    if (!m.opaque || m.opaque.width() != width || m.opaque.height() != height ||
        m.opaque.samples() != samples) {
      m.opaque = gl::Framebuffer();
      m.opaque = gl::Framebuffer(width, height, samples);
    }
    copy(m.msaa.id(), m.opaque.id(), whole);
    m.opaque_key = key;
    m.opaque_valid = true;
  }
  m.draw_layers(scene, view, projection, reuse || keep);

  if (resolve) {
    // Resolve into the kept frame, then copy it out: the same pixels as resolving directly.
    if (!m.frame || m.frame.width() != width || m.frame.height() != height) {
      m.frame = gl::Framebuffer();
      m.frame = gl::Framebuffer(width, height, 0);
    }
    blit(m.msaa.id(), m.frame.id(), whole);
    blit(m.frame.id(), target_draw, whole);
    m.frame_key = frame_key;
    m.frame_opaque = key;
    m.frame_rects = rects;
    m.frame_valid = true;
  }
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target_draw);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, target_read);
  glBindVertexArray(0);
  glUseProgram(0);
}

Image Renderer::render_image(const Scene& scene, const Camera& camera, int width, int height,
                             const std::function<void(const ImageTile&)>& over) {
  if (width < 1 || height < 1 || width > kMaxImageSize || height > kMaxImageSize) {
    throw OptionError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is out of range (1 to " + std::to_string(kMaxImageSize) + " a side)");
  }
  Impl& m = *impl_;
  const GLuint previous_draw = gl::bound_draw_framebuffer();
  const GLuint previous_read = gl::bound_read_framebuffer();
  GLint previous_viewport[4];
  glGetIntegerv(GL_VIEWPORT, previous_viewport);
  const int tile_w = std::min(width, kImageTile), tile_h = std::min(height, kImageTile);
  gl::Framebuffer target(tile_w, tile_h, 0);
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<size_t>(width) * height * 4);
  const glm::mat4 view = camera.view();
  const glm::mat4 projection = camera.projection(static_cast<float>(width) / height);
  std::vector<uint8_t> pixels;
  // Tiles from the top left; GL counts rows from the bottom.
  for (int top = 0; top < height; top += tile_h) {
    for (int left = 0; left < width; left += tile_w) {
      const int w = std::min(tile_w, width - left), h = std::min(tile_h, height - top);
      const int bottom = height - top - h;
      target.bind();
      m.draw_frame(scene, view, tile_projection(projection, width, height, left, bottom, w, h), w,
                   h);
      if (over) over(ImageTile{left, top, w, h, width, height});
      target.bind();
      pixels.resize(static_cast<size_t>(w) * h * 4);
      glPixelStorei(GL_PACK_ALIGNMENT, 1);
      glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
      for (int y = 0; y < h; ++y) {
        std::memcpy(&image.rgba[(static_cast<size_t>(top + y) * width + left) * 4],
                    &pixels[static_cast<size_t>(h - 1 - y) * w * 4], static_cast<size_t>(w) * 4);
      }
    }
  }
  for (size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, previous_draw);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, previous_read);
  glViewport(previous_viewport[0], previous_viewport[1], previous_viewport[2],
             previous_viewport[3]);
  return image;
}

Image Renderer::read_pixels(int width, int height) const {
  Image image;
  if (width <= 0 || height <= 0) return image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<size_t>(width) * height * 4);
  std::vector<uint8_t> bottom_up(image.rgba.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  const size_t row = static_cast<size_t>(width) * 4;
  for (int y = 0; y < height; ++y) {
    std::memcpy(&image.rgba[y * row], &bottom_up[(height - 1 - y) * row], row);
  }
  // Frames are opaque; a window's alpha channel may hold anything.
  for (size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
  return image;
}

}  // namespace autocage::render
