// Glyphs are rasterised one at a time into a coverage bitmap (stbtt_MakeCodepointBitmap) and
// blended into the image; pen positions follow the font's advances and kerning, rounded to pixels.
#include "render/text.h"

#include <stb_truetype.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/errors.h"

namespace autocage::render {

struct Font::Impl {
  std::vector<unsigned char> data;  // the file: stbtt_fontinfo points into it
  stbtt_fontinfo info;
};

Font::Font(const std::string& path) : impl_(std::make_unique<Impl>()) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot read the font");
  impl_->data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  const int offset = stbtt_GetFontOffsetForIndex(impl_->data.data(), 0);
  if (impl_->data.empty() || offset < 0 ||
      !stbtt_InitFont(&impl_->info, impl_->data.data(), offset)) {
    throw IoError(path, "not a TrueType font");
  }
}

Font::~Font() = default;
Font::Font(Font&&) noexcept = default;
Font& Font::operator=(Font&&) noexcept = default;

const char* Font::default_path() { return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"; }

int Font::width(const std::string& text, float pixel_height) const {
  const stbtt_fontinfo& f = impl_->info;
  const float scale = stbtt_ScaleForPixelHeight(&f, pixel_height);
  float pen = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const int c = static_cast<unsigned char>(text[i]);
    int advance = 0, bearing = 0;
    stbtt_GetCodepointHMetrics(&f, c, &advance, &bearing);
    pen += advance * scale;
    if (i + 1 < text.size()) {
      pen += scale * stbtt_GetCodepointKernAdvance(&f, c, static_cast<unsigned char>(text[i + 1]));
    }
  }
  return static_cast<int>(std::ceil(pen));
}

void Font::draw(Image& image, int x, int baseline, const std::string& text, float pixel_height,
                const glm::vec3& color) const {
  const stbtt_fontinfo& f = impl_->info;
  const float scale = stbtt_ScaleForPixelHeight(&f, pixel_height);
  const glm::vec3 ink = glm::clamp(color, 0.0f, 1.0f) * 255.0f;
  std::vector<unsigned char> glyph;
  float pen = static_cast<float>(x);
  for (size_t i = 0; i < text.size(); ++i) {
    const int c = static_cast<unsigned char>(text[i]);
    int advance = 0, bearing = 0;
    stbtt_GetCodepointHMetrics(&f, c, &advance, &bearing);
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    stbtt_GetCodepointBitmapBox(&f, c, scale, scale, &x0, &y0, &x1, &y1);
    const int w = x1 - x0, h = y1 - y0;
    if (w > 0 && h > 0) {
      glyph.assign(static_cast<size_t>(w) * h, 0);
      stbtt_MakeCodepointBitmap(&f, glyph.data(), w, h, w, scale, scale, c);
      const int left = static_cast<int>(std::lround(pen)) + x0, top = baseline + y0;
      for (int gy = 0; gy < h; ++gy) {
        const int py = top + gy;
        if (py < 0 || py >= image.height) continue;
        for (int gx = 0; gx < w; ++gx) {
          const int px = left + gx;
          if (px < 0 || px >= image.width) continue;
          const float a = glyph[static_cast<size_t>(gy) * w + gx] / 255.0f;
          if (a <= 0) continue;
          uint8_t* p = &image.rgba[(static_cast<size_t>(py) * image.width + px) * 4];
          for (int k = 0; k < 3; ++k)
            p[k] = static_cast<uint8_t>(std::lround(p[k] + a * (ink[k] - p[k])));
        }
      }
    }
    pen += advance * scale;
    if (i + 1 < text.size()) {
      pen += scale * stbtt_GetCodepointKernAdvance(&f, c, static_cast<unsigned char>(text[i + 1]));
    }
  }
}

}  // namespace autocage::render
