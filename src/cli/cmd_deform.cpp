#include "cli/commands.h"
#include "core/errors.h"

namespace autocage::cli {

int cmd_deform(const Argv&) { throw Error("'deform' is not built yet"); }

}  // namespace autocage::cli
