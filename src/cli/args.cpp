#include "cli/args.h"

#include "core/errors.h"
#include "core/options.h"

namespace autocage::cli {

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& valued,
           const std::set<std::string>& flags) {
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

}  // namespace autocage::cli
