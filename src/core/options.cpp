#include "core/options.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "core/errors.h"

namespace autocage {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

bool parse_bool(const std::string& name, const std::string& text) {
  if (text == "on" || text == "true" || text == "1" || text == "yes") return true;
  if (text == "off" || text == "false" || text == "0" || text == "no") return false;
  throw OptionError(name + ": '" + text + "' is not on/off (allowed: on, off, true, false)");
}

struct Entry {
  OptionInfo info;
  std::function<void(PipelineOptions&, const std::string&)> set;
  std::function<std::string(const PipelineOptions&)> get;
};

template <class Getter>
Entry real_option(std::string name, double lo, double hi, std::string help, Getter field) {
  std::string allowed = "a number in [" + num(lo) + ", " + num(hi) + "]";
  return {
      {name, allowed, help},
      [=](PipelineOptions& o, const std::string& t) { field(o) = parse_number(name, t, lo, hi); },
      [=](const PipelineOptions& o) { return num(field(const_cast<PipelineOptions&>(o))); }};
}

template <class Getter>
Entry int_option(std::string name, int lo, int hi, std::string help, Getter field) {
  std::string allowed = "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  return {
      {name, allowed, help},
      [=](PipelineOptions& o, const std::string& t) { field(o) = parse_whole(name, t, lo, hi); },
      [=](const PipelineOptions& o) {
        return std::to_string(field(const_cast<PipelineOptions&>(o)));
      }};
}

// An option that is "auto" (the pipeline chooses; `automatic` says so) or a value `parse` reads
// and `print` writes; `allowed` describes the value.
template <class Flag, class Parse, class Print>
Entry auto_option(std::string name, std::string allowed, std::string help, Flag automatic,
                  Parse parse, Print print) {
  return {{name, "auto or " + allowed, help},
          [=](PipelineOptions& o, const std::string& t) {
            if (t == "auto") {
              automatic(o) = true;
              return;
            }
            parse(o, t);
            automatic(o) = false;
          },
          [=](const PipelineOptions& o) {
            return automatic(const_cast<PipelineOptions&>(o)) ? std::string("auto") : print(o);
          }};
}

// An option naming one of a few values; `what` says what they are in the error message.
template <class E, class Getter>
Entry choice_option(std::string name, std::vector<std::pair<std::string, E>> choices,
                    std::string what, std::string help, Getter field) {
  std::string allowed, list;
  for (size_t i = 0; i < choices.size(); ++i) {
    const std::string& c = choices[i].first;
    allowed += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + c;
    list += (i == 0 ? "" : ", ") + c;
  }
  return {{name, allowed, help},
          [=](PipelineOptions& o, const std::string& t) {
            for (const auto& [text, value] : choices) {
              if (t == text) {
                field(o) = value;
                return;
              }
            }
            throw OptionError(name + ": '" + t + "' is not " + what + " (allowed: " + list + ")");
          },
          [=](const PipelineOptions& o) {
            const E value = field(const_cast<PipelineOptions&>(o));
            for (const auto& [text, v] : choices) {
              if (v == value) return text;
            }
            return std::string();
          }};
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = [] {
    std::vector<Entry> t;
    t.push_back(choice_option<BvType>("bv", {{"aabb", BvType::Aabb}, {"obb", BvType::Obb}},
                                      "a bounding volume",
                                      "bounding volume: axis-aligned, or oriented by PCA",
                                      [](PipelineOptions& o) -> BvType& { return o.bv.type; }));
    t.push_back(
        {{"split", "an axis list like y,y,x,x, octree:D or longest:D",
          "BV tree split plan: one axis per level, 8-way octree, or longest axis"},
         [](PipelineOptions& o, const std::string& s) { o.tree.split = SplitPlan::parse(s); },
         [](const PipelineOptions& o) { return o.tree.split.str(); }});
    t.push_back(choice_option<NetSource>(
        "net", {{"auto", NetSource::Auto}, {"hull", NetSource::Hull}, {"shell", NetSource::Shell}},
        "a net source",
        "where the net comes from: the paper's hull, the model's offset shell, or auto "
        "(hull without a face budget, shell with one)",
        [](PipelineOptions& o) -> NetSource& { return o.source; }));
    t.push_back(int_option("subdiv", -1, 6,
                           "1:4 subdivision levels of the hull (-1: until edges reach target-edge)",
                           [](PipelineOptions& o) -> int& { return o.net.subdiv_levels; }));
    t.push_back(real_option("target-edge", 1e-3, 1.0,
                            "net edge length, relative to the model's bbox diagonal",
                            [](PipelineOptions& o) -> double& { return o.net.target_edge; }));
    t.push_back(
        {{"remesh", "on or off", "remesh the subdivided hull toward near-equilateral triangles"},
         [](PipelineOptions& o, const std::string& s) { o.net.remesh = parse_bool("remesh", s); },
         [](const PipelineOptions& o) { return std::string(o.net.remesh ? "on" : "off"); }});
    t.push_back(int_option("remesh-iterations", 0, 100, "rounds of remeshing",
                           [](PipelineOptions& o) -> int& { return o.net.remesh_iterations; }));
    t.push_back(real_option("shell-cell", 1e-3, 0.25,
                            "voxel size of the offset shell, relative to the diagonal",
                            [](PipelineOptions& o) -> double& { return o.shell.cell; }));
    t.push_back(real_option("shell-offset", 0.0, 0.25,
                            "least distance of the shell from the model, relative to the diagonal "
                            "(at least 1.5 x clearance is used)",
                            [](PipelineOptions& o) -> double& { return o.shell.offset; }));
    t.push_back(int_option(
        "shell-faces", 0, 1000000,
        "faces of the net decimated from the shell (0: 4 x the face budget, at least 1200)",
        [](PipelineOptions& o) -> int& { return o.shell_faces; }));
    t.push_back(real_option("alpha", 1e-9, 1e9,
                            "spring constant of the energy (scales E, not its minimum)",
                            [](PipelineOptions& o) -> double& { return o.contract.alpha; }));
    t.push_back(auto_option(
        "attraction", "a number in [0, 1000000]",
        "beta: weight of the pull toward the model (0: the paper's energy alone; auto: " +
            num(kHullAttraction) + " with the hull's net, " + num(kShellAttraction) +
            " with the shell's)",
        [](PipelineOptions& o) -> bool& { return o.auto_attraction; },
        [](PipelineOptions& o, const std::string& s) {
          o.contract.attraction = parse_number("attraction", s, 0.0, 1e6);
        },
        [](const PipelineOptions& o) { return num(o.contract.attraction); }));
    t.push_back(real_option(
        "step", 1e-5, 0.1, "delta: length of a move to the 26 neighbours, relative to the diagonal",
        [](PipelineOptions& o) -> double& { return o.contract.step; }));
    t.push_back(real_option("min-step", 1e-5, 0.1, "delta is halved until it would fall below this",
                            [](PipelineOptions& o) -> double& { return o.contract.min_step; }));
    t.push_back(
        real_option("threshold", 0.0, 0.5,
                    "a delta ends when the energy stops falling by this fraction of its start",
                    [](PipelineOptions& o) -> double& { return o.contract.threshold; }));
    t.push_back(int_option("patience", 1, 10000,
                           "iterations without progress before delta is halved",
                           [](PipelineOptions& o) -> int& { return o.contract.patience; }));
    t.push_back(auto_option(
        "max-iter", "a whole number from 0 to 1000000",
        "cap on contraction iterations (auto: " + std::to_string(kSettleIterations) +
            " when the shell's net is decimated to a face budget afterwards, " +
            std::to_string(ContractOptions{}.max_iter) + " otherwise)",
        [](PipelineOptions& o) -> bool& { return o.auto_max_iter; },
        [](PipelineOptions& o, const std::string& s) {
          o.contract.max_iter = parse_whole("max-iter", s, 0, 1000000);
        },
        [](const PipelineOptions& o) { return std::to_string(o.contract.max_iter); }));
    t.push_back(real_option("clearance", 1e-5, 0.1,
                            "minimum cage-model distance, relative to the diagonal",
                            [](PipelineOptions& o) -> double& { return o.contract.clearance; }));
    t.push_back(choice_option<Collision>(
        "collision", {{"strict", Collision::Strict}, {"paper", Collision::Paper}}, "a mode",
        "strict: triangles kept at clearance, no self-intersection; paper: net edges must not "
        "cross model faces",
        [](PipelineOptions& o) -> Collision& { return o.contract.collision; }));
    t.push_back(int_option("faces", 0, 1000000,
                           "face budget of the cage (0: the contracted net as it is)",
                           [](PipelineOptions& o) -> int& { return o.decimate.faces; }));
    t.push_back(int_option(
        "refine-iterations", 0, 100000, "contraction iterations after decimation and flips",
        [](PipelineOptions& o) -> int& { return o.decimate.refine_iterations; }));
    return t;
  }();
  return table;
}

const Entry& find(const std::string& name) {
  for (const Entry& e : entries()) {
    if (e.info.name == name) return e;
  }
  std::string names;
  for (const Entry& e : entries()) names += (names.empty() ? "" : ", ") + e.info.name;
  throw OptionError("unknown option '" + name + "' (options: " + names + ")");
}

}  // namespace

const std::vector<OptionInfo>& option_list() {
  static const std::vector<OptionInfo> list = [] {
    std::vector<OptionInfo> l;
    for (const Entry& e : entries()) l.push_back(e.info);
    return l;
  }();
  return list;
}

void set_option(PipelineOptions& options, const std::string& name, const std::string& text) {
  find(name).set(options, text);
}

std::string get_option(const PipelineOptions& options, const std::string& name) {
  return find(name).get(options);
}

void validate_options(const PipelineOptions& o) {
  if (o.contract.min_step > o.contract.step) {
    throw OptionError("min-step (" + num(o.contract.min_step) + ") must not exceed step (" +
                      num(o.contract.step) + ")");
  }
}

nlohmann::json options_to_json(const PipelineOptions& options) {
  nlohmann::json j = nlohmann::json::object();
  for (const Entry& e : entries()) {
    const std::string v = e.get(options);
    // Numbers as numbers, the rest as strings.
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (!v.empty() && end == v.c_str() + v.size()) {
      j[e.info.name] = d;
    } else {
      j[e.info.name] = v;
    }
  }
  return j;
}

PipelineOptions options_from_json(const nlohmann::json& json, PipelineOptions base) {
  if (!json.is_object()) throw OptionError("parameters must be a JSON object of name: value");
  for (const auto& [key, value] : json.items()) {
    std::string text;
    if (value.is_string()) {
      text = value.get<std::string>();
    } else if (value.is_boolean()) {
      text = value.get<bool>() ? "on" : "off";
    } else if (value.is_number_integer()) {
      text = std::to_string(value.get<long long>());
    } else if (value.is_number()) {
      std::ostringstream s;
      s.precision(17);
      s << value.get<double>();
      text = s.str();
    } else {
      throw OptionError(key + ": expected a number, a string or a boolean");
    }
    set_option(base, key, text);
  }
  validate_options(base);
  return base;
}

PipelineOptions load_options(const std::string& path, PipelineOptions base) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the parameter file");
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte locates the problem; count lines up to it.
    const std::string s = text.str();
    const size_t at = std::min<size_t>(e.byte, s.size());
    const long line = 1 + static_cast<long>(std::count(s.begin(), s.begin() + at, '\n'));
    throw InputError(path, "not valid JSON", line);
  }
  try {
    return options_from_json(j, std::move(base));
  } catch (const OptionError& e) {
    throw InputError(path, e.what());
  }
}

double parse_number(const std::string& name, const std::string& text, double lo, double hi) {
  const std::string range = "[" + num(lo) + ", " + num(hi) + "]";
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
    throw OptionError(name + ": '" + text + "' is not a number (allowed: " + range + ")");
  }
  if (v < lo || v > hi) {
    throw OptionError(name + ": " + text + " is out of range (allowed: " + range + ")");
  }
  return v;
}

int parse_whole(const std::string& name, const std::string& text, int lo, int hi) {
  const std::string range = std::to_string(lo) + " to " + std::to_string(hi);
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    throw OptionError(name + ": '" + text + "' is not a whole number (allowed: " + range + ")");
  }
  if (v < lo || v > hi) {
    throw OptionError(name + ": " + text + " is out of range (allowed: " + range + ")");
  }
  return static_cast<int>(v);
}

}  // namespace autocage
