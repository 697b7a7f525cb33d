#include "cli/commands.h"

namespace autocage::cli {

bool wants_help(const Argv& args) {
  for (const auto& a : args) {
    if (a == "-h" || a == "--help") return true;
  }
  return false;
}

}  // namespace autocage::cli
