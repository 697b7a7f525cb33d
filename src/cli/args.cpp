#include "cli/args.h"

#include <cstdio>

#include "core/errors.h"
#include "core/options.h"

namespace autocage::cli {

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& valued,
           const std::set<std::string>& flags, const std::set<std::string>& toggles) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.size() < 2 || a[0] != '-' || a == "--") {
      positionals_.push_back(a);
      continue;
    }
    std::string name = a, value;
    bool inline_value = false;
    if (auto eq = a.find('='); eq != std::string::npos && a.rfind("--", 0) == 0) {
      name = a.substr(0, eq);
      value = a.substr(eq + 1);
      inline_value = true;
    }
    if (valued.count(name)) {
      if (!inline_value) {
        if (i + 1 >= argv.size()) throw OptionError(name + ": needs a value");
        value = argv[++i];
      }
      values_[name] = value;
    } else if (toggles.count(name)) {
      // Alone (last, or before another option) it means on; a word after it is its value.
      if (!inline_value) {
        value = "on";
        if (i + 1 < argv.size() && (argv[i + 1].empty() || argv[i + 1][0] != '-')) {
          value = argv[++i];
        }
      }
      values_[name] = value;
    } else if (flags.count(name)) {
      if (inline_value) throw OptionError(name + ": takes no value");
      flags_.insert(name);
    } else {
      // A negative number in a positional slot is still an unknown option: say so plainly.
      throw OptionError("unknown option " + name + " (see --help)");
    }
  }
}

void Args::expect_positionals(size_t min, size_t max, const std::string& usage) const {
  if (positionals_.size() < min || positionals_.size() > max) {
    throw OptionError("expected " + usage + ", got " + std::to_string(positionals_.size()) +
                      " argument(s) (see --help)");
  }
}

std::optional<std::string> Args::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::get_or(const std::string& name, const std::string& fallback) const {
  auto v = get(name);
  return v ? *v : fallback;
}

std::optional<double> Args::get_double(const std::string& name, double lo, double hi) const {
  auto v = get(name);
  if (!v) return std::nullopt;
  return parse_number(name, *v, lo, hi);
}

std::optional<int> Args::get_int(const std::string& name, int lo, int hi) const {
  auto v = get(name);
  if (!v) return std::nullopt;
  return parse_whole(name, *v, lo, hi);
}

void add_pipeline_options(std::set<std::string>& valued, std::set<std::string>& toggles) {
  valued.insert("--params");
  for (const OptionInfo& o : option_list()) {
    (o.kind == OptionKind::Toggle ? toggles : valued).insert("--" + o.name);
  }
}

PipelineOptions pipeline_options(const Args& args, const std::set<std::string>& except) {
  PipelineOptions options;
  if (auto params = args.get("--params")) options = load_options(*params);
  for (const OptionInfo& o : option_list()) {
    if (except.count(o.name)) continue;
    if (auto v = args.get("--" + o.name)) set_option(options, o.name, *v);
  }
  validate_options(options);
  return options;
}

void print_pipeline_options() {
  const PipelineOptions defaults;
  for (const OptionInfo& o : option_list()) {
    std::printf("  --%-18s %s\n  %-20s (%s; default %s)\n", o.name.c_str(), o.help.c_str(), "",
                o.allowed.c_str(), get_option(defaults, o.name).c_str());
  }
}

}  // namespace autocage::cli
