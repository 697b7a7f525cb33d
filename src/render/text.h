// Text drawn into an Image with a TrueType font, rasterised by stb_truetype (Debian's libstb): the
// labels of figures made offscreen, where there is no UI toolkit.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <string>

#include "render/renderer.h"

namespace autocage::render {

class Font {
 public:
  /// Loads a TrueType file; raises IoError if it cannot be read or is not a font.
  explicit Font(const std::string& path);
  ~Font();
  Font(Font&&) noexcept;
  Font& operator=(Font&&) noexcept;

  /// DejaVu Sans, from fonts-dejavu-core.
  static const char* default_path();

  /// The width in pixels of `text` (ASCII) at a line height of `pixel_height`.
  int width(const std::string& text, float pixel_height) const;
  /// Draws `text` with the left end of its baseline at (x, baseline), image pixels from the top
  /// left, blending `color` over the image by coverage; what falls outside is clipped.
  void draw(Image& image, int x, int baseline, const std::string& text, float pixel_height,
            const glm::vec3& color) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace autocage::render
