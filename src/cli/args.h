// A small command-line parser: positionals, "--name value", "--name=value", flags, and toggles
// ("--name on|off", or "--name" last or before another option, meaning on). Every malformed or
// unknown option raises OptionError naming the option and what it takes.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/pipeline.h"

namespace autocage::cli {

class Args {
 public:
  /// valued: options that take a value ("-o" included); flags: options that take none;
  /// toggles: options that take on/off (true/false, yes/no, 1/0) or, followed by nothing or by
  /// another option, mean "on".
  Args(const std::vector<std::string>& argv, const std::set<std::string>& valued,
       const std::set<std::string>& flags, const std::set<std::string>& toggles = {});

  const std::vector<std::string>& positionals() const { return positionals_; }
  /// Raises OptionError unless there are between min and max positionals (`usage` names them).
  void expect_positionals(size_t min, size_t max, const std::string& usage) const;

  bool has(const std::string& name) const { return values_.count(name) || flags_.count(name); }
  std::optional<std::string> get(const std::string& name) const;
  std::string get_or(const std::string& name, const std::string& fallback) const;
  /// Numbers must parse whole and fall in [lo, hi].
  std::optional<double> get_double(const std::string& name, double lo, double hi) const;
  std::optional<int> get_int(const std::string& name, int lo, int hi) const;

 private:
  std::vector<std::string> positionals_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

/// The names of the pipeline's options as every command that runs it takes them (--NAME for each
/// option of core/options.h, toggles included, and --params FILE.json).
void add_pipeline_options(std::set<std::string>& valued, std::set<std::string>& toggles);
/// The pipeline's options from --params (if given) and then the --NAME options, checked together;
/// the options named in `except` (without "--") are left as --params or the defaults set them,
/// for a command that reads them its own way (generate's list of face budgets).
PipelineOptions pipeline_options(const Args& args, const std::set<std::string>& except = {});
/// Prints the pipeline options' help (name, help, allowed values, default), for --help.
void print_pipeline_options();

}  // namespace autocage::cli
