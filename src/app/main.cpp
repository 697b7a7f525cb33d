// autocage-viewer [MODEL] [--script FILE]: the teaching viewer of the cage pipeline.
#include <iostream>
#include <string>

#include "app/viewer.h"

namespace {

constexpr const char* kUsage =
    "usage: autocage-viewer [MODEL] [--script FILE]\n"
    "  MODEL          OBJ, OFF or STL (default: assets/bunny.obj if it can be found)\n"
    "  --script FILE  run the commands in FILE between frames (see src/app/script.h)\n";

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
