// png_check [--distinct] A.png B.png ...: exits 1 unless every image reads, is not blank (at
// least 1% of its pixels differ from its most common colour) and, with --distinct, no two of
// them are (nearly) the same picture. Used by the viewer's window tests.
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

}  // namespace

int main(int argc, char** argv) {
  bool distinct = false;
  std::vector<Picture> pictures;
  bool ok = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--distinct") {
      distinct = true;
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
