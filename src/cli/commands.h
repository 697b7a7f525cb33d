// The subcommands of `autocage`. Each takes its arguments (after the subcommand's name) and
// returns the exit code; errors are raised as autocage::Error and mapped to codes by main().
#pragma once

#include <string>
#include <vector>

#include "core/prepare_model.h"

namespace autocage::cli {

using Argv = std::vector<std::string>;

int cmd_generate(const Argv& args);
int cmd_check(const Argv& args);
int cmd_render(const Argv& args);
int cmd_deform(const Argv& args);

/// True if `args` asks for help (-h or --help).
bool wants_help(const Argv& args);

/// One line on stderr saying what preparing the model ignored, if it ignored anything.
void say_what_was_ignored(const ModelPreparation& preparation);

/// The file generate writes the nested level of `budget` faces of CAGE.obj to: CAGE.1000.obj.
std::string level_path(const std::string& output, int budget);

}  // namespace autocage::cli
