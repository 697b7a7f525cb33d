// autocage-viewer [MODEL] [--script FILE] [--size WxH]: the teaching viewer of the cage pipeline.
#include <cstdio>
#include <iostream>
#include <string>

#include "app/viewer.h"

namespace {

constexpr const char* kUsage =
    "usage: autocage-viewer [MODEL] [--script FILE] [--size WxH]\n"
    "  MODEL          OBJ, OFF, STL, PLY, glTF or GLB (default: assets/bunny.obj if it can be found)\n"
    "  --script FILE  run the commands in FILE between frames (see src/app/script.h)\n"
    "  --size WxH     the window's initial size in pixels (default 1280x800)\n";

// "1024x768" -> true and the two sizes; anything else (or a size outside 64..16384) -> false.
bool parse_size(const std::string& text, int* width, int* height) {
  int w = 0, h = 0, used = 0;
  if (std::sscanf(text.c_str(), "%dx%d%n", &w, &h, &used) != 2) return false;
  if (used != static_cast<int>(text.size())) return false;
  if (w < 64 || h < 64 || w > 16384 || h > 16384) return false;
  *width = w;
  *height = h;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  autocage::app::ViewerArgs args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      return 0;
    }
    if (arg == "--script" || arg.rfind("--script=", 0) == 0) {
      if (arg != "--script") {
        args.script = arg.substr(9);
      } else if (i + 1 < argc) {
        args.script = argv[++i];
      } else {
        std::cerr << "error: --script needs a file\n" << kUsage;
        return 2;
      }
    } else if (arg == "--size" || arg.rfind("--size=", 0) == 0) {
      std::string size;
      if (arg != "--size") {
        size = arg.substr(7);
      } else if (i + 1 < argc) {
        size = argv[++i];
      }
      if (!parse_size(size, &args.width, &args.height)) {
        std::cerr << "error: --size needs WIDTHxHEIGHT (64 to 16384 each), e.g. 1024x768\n"
                  << kUsage;
        return 2;
      }
    } else if (!arg.empty() && arg[0] == '-') {
      std::cerr << "error: unknown option '" << arg << "'\n" << kUsage;
      return 2;
    } else if (args.model.empty()) {
      args.model = arg;
    } else {
      std::cerr << "error: more than one model given ('" << arg << "')\n" << kUsage;
      return 2;
    }
  }
  return autocage::app::run_viewer(args);
}
