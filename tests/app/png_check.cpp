// png_check [--distinct] [--size WxH] A.png B.png ...: exits 1 unless every image reads, is not
// blank (at least 1% of its pixels differ from its most common colour), has the size given and,
// with --distinct, no two of them are (nearly) the same picture.
// png_check --differ-in X0,Y0-X1,Y1 PLAIN.png OTHER.png: exits 1 unless the two differ inside the
// rectangle (pixels from the top left) and, but for rounding, nowhere else.
// png_check --same A.png B.png: exits 1 unless they are (nearly) the same picture.
// Used by the viewer's window tests.
#include <stb_image.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace {

struct Picture {
  std::string path;
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
};

bool read(const std::string& path, Picture& picture) {
  int n = 0;
  unsigned char* data = stbi_load(path.c_str(), &picture.width, &picture.height, &n, 3);
  if (!data) return false;
  picture.path = path;
  picture.rgb.assign(data, data + static_cast<size_t>(picture.width) * picture.height * 3);
  stbi_image_free(data);
  return true;
}

double varied_fraction(const Picture& p) {
  std::map<unsigned, size_t> counts;
  const size_t pixels = p.rgb.size() / 3;
  for (size_t i = 0; i < pixels; ++i) {
    ++counts[p.rgb[3 * i] << 16 | p.rgb[3 * i + 1] << 8 | p.rgb[3 * i + 2]];
  }
  size_t most = 0;
  for (const auto& c : counts) most = std::max(most, c.second);
  return pixels ? 1.0 - static_cast<double>(most) / pixels : 0.0;
}

// Fraction of pixels whose colour differs by more than a rounding error.
double difference(const Picture& a, const Picture& b) {
  if (a.width != b.width || a.height != b.height) return 1.0;
  size_t differ = 0;
  const size_t pixels = a.rgb.size() / 3;
  for (size_t i = 0; i < pixels; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::abs(a.rgb[3 * i + k] - b.rgb[3 * i + k]) > 2) {
        ++differ;
        break;
      }
    }
  }
  return pixels ? static_cast<double>(differ) / pixels : 0.0;
}

bool differs(const Picture& a, const Picture& b, size_t i) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(a.rgb[3 * i + k] - b.rgb[3 * i + k]) > 2) return true;
  }
  return false;
}

// Inside the rectangle at least 0.2% of the pixels (and 20) differ; outside it, grown by a
// margin for anti-aliasing, at most 0.05%.
int differ_in(const std::string& rect, const Picture& a, const Picture& b) {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  if (std::sscanf(rect.c_str(), "%d,%d-%d,%d", &x0, &y0, &x1, &y1) != 4 || x1 <= x0 || y1 <= y0) {
    std::printf("--differ-in: '%s' is not X0,Y0-X1,Y1\n", rect.c_str());
    return 1;
  }
  if (a.width != b.width || a.height != b.height) {
    std::printf("%s and %s differ in size\n", a.path.c_str(), b.path.c_str());
    return 1;
  }
  constexpr int kMargin = 8;
  size_t inside = 0, inside_differ = 0, outside = 0, outside_differ = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const size_t i = static_cast<size_t>(y) * a.width + x;
      if (x >= x0 && x < x1 && y >= y0 && y < y1) {
        ++inside;
        inside_differ += differs(a, b, i);
      } else if (x < x0 - kMargin || x >= x1 + kMargin || y < y0 - kMargin || y >= y1 + kMargin) {
        ++outside;
        outside_differ += differs(a, b, i);
      }
    }
  }
  const double in = inside ? static_cast<double>(inside_differ) / inside : 0;
  const double out = outside ? static_cast<double>(outside_differ) / outside : 0;
  std::printf("%s vs %s: %.2f%% of %zu pixels differ inside %s, %.3f%% of %zu outside\n",
              b.path.c_str(), a.path.c_str(), 100 * in, inside, rect.c_str(), 100 * out, outside);
  const bool ok = in >= 0.002 && inside_differ >= 20 && out <= 0.0005;
  if (!ok)
    std::printf("%s: not changed where it should be, or changed elsewhere\n", b.path.c_str());
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--differ-in") {
    Picture a, b;
    if (!read(argv[3], a) || !read(argv[4], b)) {
      std::printf("cannot read %s or %s\n", argv[3], argv[4]);
      return 1;
    }
    return differ_in(argv[2], a, b);
  }
  if (argc == 4 && std::string(argv[1]) == "--same") {
    Picture a, b;
    if (!read(argv[2], a) || !read(argv[3], b)) {
      std::printf("cannot read %s or %s\n", argv[2], argv[3]);
      return 1;
    }
    const double d = difference(a, b);
    std::printf("%s vs %s: %.3f%% of the pixels differ\n", argv[2], argv[3], 100 * d);
    return d < 0.0005 ? 0 : 1;
  }
  int want_w = 0, want_h = 0;
  bool distinct = false;
  std::vector<Picture> pictures;
  bool ok = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--distinct") {
      distinct = true;
      continue;
    }
    if (arg == "--size" && i + 1 < argc) {
      std::sscanf(argv[++i], "%dx%d", &want_w, &want_h);
      continue;
    }
    Picture p;
    if (!read(arg, p)) {
      std::printf("%s: cannot read it as an image\n", arg.c_str());
      ok = false;
      continue;
    }
    const double varied = varied_fraction(p);
    std::printf("%s: %dx%d, %.1f%% of the pixels away from the background\n", arg.c_str(), p.width,
                p.height, 100 * varied);
    if (varied < 0.01) {
      std::printf("%s: blank\n", arg.c_str());
      ok = false;
    }
    if (want_w > 0 && (p.width != want_w || p.height != want_h)) {
      std::printf("%s: %dx%d, not %dx%d\n", arg.c_str(), p.width, p.height, want_w, want_h);
      ok = false;
    }
    pictures.push_back(std::move(p));
  }
  if (distinct) {
    for (size_t i = 0; i < pictures.size(); ++i) {
      for (size_t j = i + 1; j < pictures.size(); ++j) {
        const double d = difference(pictures[i], pictures[j]);
        if (d < 0.0005) {
          std::printf("%s and %s: the same picture (%.3f%% of the pixels differ)\n",
                      pictures[i].path.c_str(), pictures[j].path.c_str(), 100 * d);
          ok = false;
        }
      }
    }
  }
  if (pictures.empty()) ok = false;
  return ok ? 0 : 1;
}
