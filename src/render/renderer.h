// The OpenGL 3.3 core renderer. It draws into whatever context is current (a GLFW window or an
// OSMesa buffer), so the viewer and the headless CLI share all of it. Meshes are uploaded once per
// revision; draw() renders a Scene through a 4x multisample framebuffer and resolves it into the
// framebuffer that was bound when it was called. On that path it keeps the opaque pass and the
// last frame (two more framebuffers of the window's size) and reuses them while their inputs are
// unchanged, with identical pixels: a playing contraction redraws only the cage, and only in the
// screen rectangle of the old and the new cage.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/pipeline.h"
#include "render/camera.h"
#include "render/overlay.h"
#include "render/scene.h"

namespace autocage::render {

/// An 8-bit RGBA image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
};

/// The largest side of an image render_image makes, and the tiles it draws it in.
constexpr int kMaxImageSize = 8192;
constexpr int kImageTile = 2048;

/// Where a tile of render_image lies: pixels [x, x + width) x [y, y + height) of the image,
/// rows from the top, in an image of image_width x image_height.
struct ImageTile {
  int x = 0, y = 0, width = 0, height = 0;
  int image_width = 0, image_height = 0;
};

/// Writes a PNG (stb) atomically; raises IoError.
void write_png(const std::string& path, const Image& image);
/// Reads a PNG into RGBA (for golden-image tests); raises InputError.
Image read_png(const std::string& path);

class Renderer {
 public:
  /// Needs a current OpenGL 3.3 core context whose functions glad has loaded. Finds and compiles
  /// the shaders; raises Error with the GLSL log if one fails.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The model mesh (positions may change later through the same call: deformation).
  void set_model(const Mesh& model);
  /// The stage products of `state`; layers whose data is unchanged since the last call are not
  /// uploaded again. cage_colors: a colour for each vertex of state.cage (an overlay such as the
  /// distance to the model), shown on the cage layer and on the net layer while the net is the
  /// cage; null or empty: the layers' own colours.
  void set_state(const PipelineState& state, const std::vector<glm::vec3>* cage_colors = nullptr);
  /// A cage to show in the Cage layer instead of the state's (e.g. `autocage render --cage`, or a
  /// deformed cage); nullptr goes back to the state's.
  void set_cage_override(const Mesh* cage);

  /// Marks drawn over the scene (overlay.h), replacing the last ones; an empty overlay: none.
  void set_overlay(const Overlay& overlay);

  /// Renders into the currently bound framebuffer, viewport (0, 0, width, height).
  void draw(const Scene& scene, const Camera& camera, int width, int height);
  /// Whether draw() with these inputs would give the image of the last draw() again (it would copy
  /// the kept frame): a caller can then reuse what it drew over that image too.
  bool unchanged(const Scene& scene, const Camera& camera, int width, int height) const;
  /// The scene as draw() would show it in a width x height viewport, drawn offscreen at any size
  /// up to kMaxImageSize a side in tiles of at most kImageTile (sizes in pixels are the scene's:
  /// see Scene::pixel_scale). `over` may draw more into each tile while its framebuffer is
  /// bound, before it is read (the viewer's panels). Raises OptionError for a size out of range.
  /// The framebuffer bindings and the viewport are left as they were.
  Image render_image(const Scene& scene, const Camera& camera, int width, int height,
                     const std::function<void(const ImageTile&)>& over = {});

  /// Reads the currently bound framebuffer back (call after draw, before a swap).
  Image read_pixels(int width, int height) const;

  /// How many layer uploads have been made so far (tests check that unchanged layers are skipped).
  size_t upload_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// An offscreen OpenGL 3.3 core context (OSMesa, no display needed), current while it lives.
class HeadlessContext {
 public:
  HeadlessContext(int width, int height);  // raises Error if OSMesa cannot give GL 3.3 core
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void* context_ = nullptr;
  std::vector<unsigned char> buffer_;
  int width_ = 0, height_ = 0;
};

}  // namespace autocage::render
