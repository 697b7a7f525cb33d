#include "cli/commands.h"
#include "core/errors.h"

namespace autocage::cli {

int cmd_generate(const Argv&) { throw Error("'generate' is not built yet"); }

}  // namespace autocage::cli
