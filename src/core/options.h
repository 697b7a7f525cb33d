// The pipeline's options by name: one table shared by the CLI (--name value), the viewer (its
// parameter panel, built from the table, and the script's `set name value`) and JSON parameter
// files ({"name": value}). Each option names the stage it first affects: a change drops the
// states from that stage on (first_stage_changed()).
#pragma once

#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "core/pipeline.h"

namespace autocage {

enum class OptionKind {
  Real,    // a number in [lo, hi]
  Whole,   // a whole number in [lo, hi]
  Choice,  // one of `choices`
  Toggle,  // on or off
  Text,    // free text the option parses itself (the split plan)
};

struct OptionInfo {
  std::string name;            // "step"
  std::string allowed;         // "a number in [1e-05, 0.1]"
  std::string help;            // one line
  std::string section;         // where the viewer's panel lists it ("Elastic contraction", ...)
  Stage stage = Stage::Model;  // the first stage it affects
  OptionKind kind = OptionKind::Real;
  double lo = 0, hi = 0;             // Real and Whole: the range
  bool automatic = false;            // "auto" is allowed too: the pipeline chooses
  std::vector<std::string> choices;  // Choice
  // Whether the option matters for these options (the shell's only with the shell's net, say);
  // empty: always.
  std::function<bool(const PipelineOptions&)> applies;
};

/// Every option, in the order a help text lists them.
const std::vector<OptionInfo>& option_list();
/// The sections of OptionInfo::section, in the order a panel shows them.
const std::vector<std::string>& option_sections();
/// The option named `name`; raises OptionError naming the options otherwise.
const OptionInfo& option_info(const std::string& name);

/// Sets option `name` from `text`. Raises OptionError("name: ... (allowed: ...)").
void set_option(PipelineOptions& options, const std::string& name, const std::string& text);
/// The option's current value as text (what set_option accepts); "auto" for an automatic one.
std::string get_option(const PipelineOptions& options, const std::string& name);
/// The value an automatic option stands for with these options (the pipeline's choice), as text;
/// get_option for the others.
std::string effective_option(const PipelineOptions& options, const std::string& name);

/// Which stage is the first one a change from `a` to `b` affects (the earliest stage of the
/// options whose values differ; kStageCount: none).
Stage first_stage_changed(const PipelineOptions& a, const PipelineOptions& b);

/// The fewest faces a closed cage has (a tetrahedron's): a smaller budget is refused.
constexpr int kFewestCageFaces = 4;

/// Checks the options together (each value alone is checked by set_option), and a face budget
/// below kFewestCageFaces. Raises OptionError.
void validate_options(const PipelineOptions& options);

/// JSON: an object of name -> value (numbers, strings or booleans). Unknown keys are errors.
/// `resolved`: an automatic option that is unset gives what it stands for instead of "auto".
nlohmann::json options_to_json(const PipelineOptions& options, bool resolved = false);
PipelineOptions options_from_json(const nlohmann::json& json, PipelineOptions base = {});
/// Reads a JSON parameter file; raises InputError(path, ...) if it is not valid JSON or a value
/// is refused.
PipelineOptions load_options(const std::string& path, PipelineOptions base = {});

/// Parses a finite number in [lo, hi]; raises OptionError("name: ...") naming the range.
double parse_number(const std::string& name, const std::string& text, double lo, double hi);
/// Parses a whole number in [lo, hi]; raises OptionError("name: ...") naming the range.
int parse_whole(const std::string& name, const std::string& text, int lo, int hi);
/// Parses on/off (also true/false, yes/no, 1/0); raises OptionError("name: ...").
bool parse_toggle(const std::string& name, const std::string& text);

}  // namespace autocage
