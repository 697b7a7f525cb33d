#include "cli/commands.h"
#include "core/errors.h"

namespace autocage::cli {

int cmd_check(const Argv&) { throw Error("'check' is not built yet"); }

}  // namespace autocage::cli
