// The pipeline's options by name, as the script's `set` command and the exported report spell
// them. No window or GL: the script parser and its tests use these too.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/pipeline.h"

namespace autocage::app {

/// The names `set_option` accepts, in the order the help lists them.
const std::vector<std::string>& option_names();

/// Sets one field of `options` from text, e.g. ("bv", "obb"), ("split", "y,y,x,x"),
/// ("subdiv", "-1"), ("remesh", "off"). Raises OptionError naming the option and what it takes.
void set_option(PipelineOptions& options, const std::string& name, const std::string& value);

/// Every option, keyed by the names above.
nlohmann::json options_to_json(const PipelineOptions& options);
nlohmann::json report_to_json(const StepReport& report);

const char* bv_type_name(BvType type);          // "aabb", "obb"
const char* collision_name(Collision mode);     // "strict", "paper"

}  // namespace autocage::app
