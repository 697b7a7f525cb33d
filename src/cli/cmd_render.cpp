#include "cli/commands.h"
#include "core/errors.h"

namespace autocage::cli {

int cmd_render(const Argv&) { throw Error("'render' is not built yet"); }

}  // namespace autocage::cli
