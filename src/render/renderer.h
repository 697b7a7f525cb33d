// The OpenGL 3.3 core renderer. It draws into whatever context is current (a GLFW window or an
// OSMesa buffer), so the viewer and the headless CLI share all of it. Meshes are uploaded once per
// revision; draw() renders a Scene through a 4x multisample framebuffer and resolves it into the
// framebuffer that was bound when it was called. On that path it keeps the opaque pass and the
// last frame (two more framebuffers of the window's size) and reuses them while their inputs are
// unchanged, with identical pixels: a playing contraction redraws only the cage, and only in the
// screen rectangle of the old and the new cage.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/pipeline.h"
#include "render/camera.h"
#include "render/scene.h"

namespace autocage::render {

/// An 8-bit RGBA image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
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
  /// uploaded again.
  void set_state(const PipelineState& state);
  /// A cage to show in the Cage layer instead of the state's (e.g. `autocage render --cage`, or a
  /// deformed cage); nullptr goes back to the state's.
  void set_cage_override(const Mesh* cage);

  /// Renders into the currently bound framebuffer, viewport (0, 0, width, height).
  void draw(const Scene& scene, const Camera& camera, int width, int height);
  /// Whether draw() with these inputs would give the image of the last draw() again (it would copy
  /// the kept frame): a caller can then reuse what it drew over that image too.
  bool unchanged(const Scene& scene, const Camera& camera, int width, int height) const;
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
