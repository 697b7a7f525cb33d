#include <cstdio>
#include <filesystem>

#include "cli/commands.h"

namespace autocage::cli {

bool wants_help(const Argv& args) {
  for (const auto& a : args) {
    if (a == "-h" || a == "--help") return true;
  }
  return false;
}

void say_what_was_ignored(const ModelPreparation& preparation) {
  const std::string line = preparation.summary();
  if (!line.empty()) std::fprintf(stderr, "%s\n", line.c_str());
}

std::string level_path(const std::string& output, int budget) {
  std::filesystem::path p(output);
  const std::string ext = p.extension().string();
  p.replace_filename(p.stem().string() + "." + std::to_string(budget) + ext);
  return p.string();
}

}  // namespace autocage::cli
