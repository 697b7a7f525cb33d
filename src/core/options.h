// The pipeline's options by name: one table shared by the CLI (--name value), the viewer
// (its panels and the script's `set name value`) and JSON parameter files ({"name": value}).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/pipeline.h"

namespace autocage {

struct OptionInfo {
  std::string name;     // "step"
  std::string allowed;  // "a number in (0, 0.1]"
  std::string help;     // one line
};

/// Every option, in the order a help text lists them.
const std::vector<OptionInfo>& option_list();

/// Sets option `name` from `text`. Raises OptionError("name: ... (allowed: ...)").
void set_option(PipelineOptions& options, const std::string& name, const std::string& text);
/// The option's current value as text (what set_option accepts).
std::string get_option(const PipelineOptions& options, const std::string& name);

/// Checks the options together (each value alone is checked by set_option). Raises OptionError.
void validate_options(const PipelineOptions& options);

/// JSON: an object of name -> value (numbers, strings or booleans). Unknown keys are errors.
nlohmann::json options_to_json(const PipelineOptions& options);
PipelineOptions options_from_json(const nlohmann::json& json, PipelineOptions base = {});
/// Reads a JSON parameter file; raises InputError(path, ...) if it is not valid JSON or a value
/// is refused.
PipelineOptions load_options(const std::string& path, PipelineOptions base = {});

/// Parses a finite number in [lo, hi]; raises OptionError("name: ...") naming the range.
double parse_number(const std::string& name, const std::string& text, double lo, double hi);
/// Parses a whole number in [lo, hi]; raises OptionError("name: ...") naming the range.
int parse_whole(const std::string& name, const std::string& text, int lo, int hi);

}  // namespace autocage
