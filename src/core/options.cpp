#include "core/options.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <type_traits>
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

struct Entry {
  OptionInfo info;
  std::function<void(PipelineOptions&, const std::string&)> set;
  std::function<std::string(const PipelineOptions&)> get;
  // For an automatic option: the value the pipeline chooses.
  std::function<std::string(const PipelineOptions&)> effective;
};

// Where an option appears, what it affects first and when it applies.
struct Place {
  std::string section;
  Stage stage;
  std::function<bool(const PipelineOptions&)> applies = {};
};

Entry entry(std::string name, std::string allowed, std::string help, const Place& place,
            OptionKind kind) {
  Entry e;
  e.info.name = std::move(name);
  e.info.allowed = std::move(allowed);
  e.info.help = std::move(help);
  e.info.section = place.section;
  e.info.stage = place.stage;
  e.info.kind = kind;
  e.info.applies = place.applies;
  return e;
}

std::string real_range(double lo, double hi) {
  return "a number in [" + num(lo) + ", " + num(hi) + "]";
}
std::string whole_range(int lo, int hi) {
  return "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
}

template <class Field>
Entry real_option(std::string name, double lo, double hi, const Place& place, std::string help,
                  Field field) {
  Entry e = entry(name, real_range(lo, hi), std::move(help), place, OptionKind::Real);
  e.info.lo = lo;
  e.info.hi = hi;
  e.set = [=](PipelineOptions& o, const std::string& t) {
    field(o) = parse_number(name, t, lo, hi);
  };
  e.get = [=](const PipelineOptions& o) { return num(field(const_cast<PipelineOptions&>(o))); };
  return e;
}

template <class Field>
Entry whole_option(std::string name, int lo, int hi, const Place& place, std::string help,
                   Field field) {
  Entry e = entry(name, whole_range(lo, hi), std::move(help), place, OptionKind::Whole);
  e.info.lo = lo;
  e.info.hi = hi;
  e.set = [=](PipelineOptions& o, const std::string& t) {
    field(o) = parse_whole(name, t, lo, hi);
  };
  e.get = [=](const PipelineOptions& o) {
    return std::to_string(field(const_cast<PipelineOptions&>(o)));
  };
  return e;
}

// "auto" (the field unset: the pipeline chooses what `effective` says) or a value in [lo, hi].
template <class T, class Field, class Effective>
Entry auto_option(std::string name, T lo, T hi, const Place& place, std::string help, Field field,
                  Effective effective) {
  constexpr bool whole = std::is_integral_v<T>;
  const std::string range = whole ? whole_range(lo, hi) : real_range(lo, hi);
  Entry e = entry(name, "auto or " + range, std::move(help), place,
                  whole ? OptionKind::Whole : OptionKind::Real);
  e.info.lo = lo;
  e.info.hi = hi;
  e.info.automatic = true;
  auto text = [](T v) { return whole ? std::to_string(static_cast<long long>(v)) : num(v); };
  e.set = [=](PipelineOptions& o, const std::string& t) {
    std::optional<T>& f = field(o);
    if (t == "auto") {
      f.reset();
    } else if constexpr (whole) {
      f = parse_whole(name, t, lo, hi);
    } else {
      f = parse_number(name, t, lo, hi);
    }
  };
  e.get = [=](const PipelineOptions& o) {
    const std::optional<T>& f = field(const_cast<PipelineOptions&>(o));
    return f ? text(*f) : std::string("auto");
  };
  e.effective = [=](const PipelineOptions& o) { return text(effective(o)); };
  return e;
}

template <class Field>
Entry toggle_option(std::string name, const Place& place, std::string help, Field field) {
  Entry e = entry(name, "on or off", std::move(help), place, OptionKind::Toggle);
  e.set = [=](PipelineOptions& o, const std::string& t) { field(o) = parse_toggle(name, t); };
  e.get = [=](const PipelineOptions& o) {
    return std::string(field(const_cast<PipelineOptions&>(o)) ? "on" : "off");
  };
  return e;
}

// An option naming one of a few values; `what` says what they are in the error message. With
// `resolve`, one of them ("auto") stands for what resolve() makes of the options, which the
// option's effective value names.
template <class E, class Field>
Entry choice_option(std::string name, std::vector<std::pair<std::string, E>> choices,
                    std::string what, const Place& place, std::string help, Field field,
                    std::function<E(const PipelineOptions&)> resolve = {}) {
  std::string allowed, list;
  std::vector<std::string> names;
  for (size_t i = 0; i < choices.size(); ++i) {
    const std::string& c = choices[i].first;
    allowed += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + c;
    list += (i == 0 ? "" : ", ") + c;
    names.push_back(c);
  }
  Entry e = entry(name, allowed, std::move(help), place, OptionKind::Choice);
  e.info.choices = names;
  e.set = [=](PipelineOptions& o, const std::string& t) {
    for (const auto& [text, value] : choices) {
      if (t == text) {
        field(o) = value;
        return;
      }
    }
    throw OptionError(name + ": '" + t + "' is not " + what + " (allowed: " + list + ")");
  };
  auto text_of = [choices](E value) {
    for (const auto& [text, v] : choices) {
      if (v == value) return text;
    }
    return std::string();
  };
  e.get = [=](const PipelineOptions& o) { return text_of(field(const_cast<PipelineOptions&>(o))); };
  if (resolve) e.effective = [=](const PipelineOptions& o) { return text_of(resolve(o)); };
  return e;
}

bool from_shell(const PipelineOptions& o) { return net_source(o) == NetSource::Shell; }
bool from_hull(const PipelineOptions& o) { return net_source(o) == NetSource::Hull; }
bool with_budget(const PipelineOptions& o) { return o.faces > 0; }

const std::string kTree = "Bounding volume and tree", kNet = "Triangular net",
                  kContract = "Elastic contraction", kBudget = "Face budget", kCage = "Cage";

std::vector<Entry> make_table() {
  std::vector<Entry> t;
  t.push_back(choice_option<BvType>("bv", {{"aabb", BvType::Aabb}, {"obb", BvType::Obb}},
                                    "a bounding volume", {kTree, Stage::Bv},
                                    "bounding volume: axis-aligned, or oriented by PCA",
                                    [](PipelineOptions& o) -> BvType& { return o.bv.type; }));
  {
    Entry e = entry("split", "an axis list like y,y,x,x, octree:D or longest:D",
                    "BV tree split plan: one axis per level, 8-way octree, or longest axis",
                    {kTree, Stage::Tree}, OptionKind::Text);
    e.set = [](PipelineOptions& o, const std::string& s) { o.tree.split = SplitPlan::parse(s); };
    e.get = [](const PipelineOptions& o) { return o.tree.split.str(); };
    t.push_back(e);
  }
  t.push_back(auto_option<double>(
      "clearance", 1e-5, 0.1, {kTree, Stage::Hull},
      "least cage-model distance, relative to the diagonal (the hull grows by twice it, the "
      "shell keeps 1.5 times it; auto: " +
          num(kClearance) + " up to " + std::to_string(kFineBudget) + " faces, down to " +
          num(kClearance / kMaxBudgetScale) + " from " + std::to_string(kFinestBudget) +
          ", as 1 / sqrt(faces) between)",
      [](PipelineOptions& o) -> std::optional<double>& { return o.clearance; }, clearance_of));
  t.push_back(whole_option("faces", 0, 1000000, {kBudget, Stage::Shell},
                           "face budget of the cage (0: the contracted net as it is; at least " +
                               std::to_string(kFewestCageFaces) +
                               ", and a closed cage's faces are even: an odd budget gives one "
                               "fewer)",
                           [](PipelineOptions& o) -> int& { return o.faces; }));
  t.push_back(choice_option<NetSource>(
      "net", {{"auto", NetSource::Auto}, {"hull", NetSource::Hull}, {"shell", NetSource::Shell}},
      "a net source", {kNet, Stage::Shell},
      "where the net comes from: the paper's hull, the model's offset shell, or auto "
      "(hull without a face budget, shell with one)",
      [](PipelineOptions& o) -> NetSource& { return o.source; }, net_source));
  t.push_back(auto_option<double>(
      "shell-cell", kFinestShellCell, 0.25, {kNet, Stage::Shell, from_shell},
      "voxel size of the offset shell, relative to the diagonal (auto: " + num(kShellCell) +
          " up to " + std::to_string(kShellBudget) +
          " faces, as 1 / sqrt(faces) above, finer where the shell would have fewer than " +
          std::to_string(kShellFacesPerFace) + " x the budget's faces)",
      [](PipelineOptions& o) -> std::optional<double>& { return o.shell.cell; }, shell_cell_of));
  t.push_back(real_option("shell-offset", 0.0, 0.25, {kNet, Stage::Shell, from_shell},
                          "least distance of the shell from the model, relative to the diagonal "
                          "(at least 1.5 x clearance is used)",
                          [](PipelineOptions& o) -> double& { return o.shell.offset; }));
  t.push_back(auto_option<int>(
      "shell-pieces", 0, 100000, {kNet, Stage::Shell, from_shell},
      "most pieces plus handles of the shell, narrower gaps bridged first (0: any; auto: the "
      "face budget / 24)",
      [](PipelineOptions& o) -> std::optional<int>& { return o.shell.max_components; },
      [](const PipelineOptions& o) { return *shell_options(o).max_components; }));
  t.push_back(auto_option<int>(
      "shell-faces", 4, 1000000, {kNet, Stage::Net, from_shell},
      "faces of the net decimated from the shell (auto: 4 x the face budget, at least 1200)",
      [](PipelineOptions& o) -> std::optional<int>& { return o.shell_faces; }, shell_net_faces));
  t.push_back(real_option("min-angle", 0.0, 30.0, {kBudget, Stage::Net},
                          "no edge collapse or flip may make a triangle angle below this "
                          "(degrees)",
                          [](PipelineOptions& o) -> double& { return o.min_angle_deg; }));
  t.push_back(whole_option("subdiv", -1, 6, {kNet, Stage::Net, from_hull},
                           "1:4 subdivision levels of the hull (-1: until edges reach "
                           "target-edge)",
                           [](PipelineOptions& o) -> int& { return o.net.subdiv_levels; }));
  t.push_back(real_option("target-edge", 1e-3, 1.0, {kNet, Stage::Net, from_hull},
                          "net edge length, relative to the model's bbox diagonal",
                          [](PipelineOptions& o) -> double& { return o.net.target_edge; }));
  t.push_back(toggle_option("remesh", {kNet, Stage::Net, from_hull},
                            "remesh the subdivided hull toward near-equilateral triangles",
                            [](PipelineOptions& o) -> bool& { return o.net.remesh; }));
  t.push_back(whole_option("remesh-iterations", 0, 100, {kNet, Stage::Net, from_hull},
                           "rounds of remeshing",
                           [](PipelineOptions& o) -> int& { return o.net.remesh_iterations; }));
  t.push_back(real_option("alpha", 1e-9, 1e9, {kContract, Stage::Contract},
                          "spring constant of the energy (scales E, not its minimum)",
                          [](PipelineOptions& o) -> double& { return o.contract.alpha; }));
  t.push_back(auto_option<double>(
      "attraction", 0.0, 1e6, {kContract, Stage::Contract},
      "beta: weight of the pull toward the model (0: the paper's energy alone; auto: " +
          num(kHullAttraction) + " with the hull's net, " + num(kShellAttraction) +
          " with the shell's, " + num(kModelDecimationAttraction) +
          " when the model-aware decimation takes the shell itself)",
      [](PipelineOptions& o) -> std::optional<double>& { return o.contract.attraction; },
      [](const PipelineOptions& o) { return *contraction_options(o).attraction; }));
  t.push_back(real_option("step", 1e-5, 0.1, {kContract, Stage::Contract},
                          "delta: length of a move to the 26 neighbours, relative to the diagonal",
                          [](PipelineOptions& o) -> double& { return o.contract.step; }));
  t.push_back(real_option("min-step", 1e-5, 0.1, {kContract, Stage::Contract},
                          "delta is halved until it would fall below this",
                          [](PipelineOptions& o) -> double& { return o.contract.min_step; }));
  t.push_back(
      real_option("threshold", 0.0, 0.5, {kContract, Stage::Contract},
                  "a delta ends when the energy stops falling by this fraction of its start",
                  [](PipelineOptions& o) -> double& { return o.contract.threshold; }));
  t.push_back(whole_option("patience", 1, 10000, {kContract, Stage::Contract},
                           "iterations without progress before delta is halved",
                           [](PipelineOptions& o) -> int& { return o.contract.patience; }));
  t.push_back(auto_option<int>(
      "max-iter", 0, 1000000, {kContract, Stage::Contract},
      "cap on contraction iterations (auto: " + std::to_string(kSettleIterations) +
          " when the shell's net is decimated to a face budget afterwards, up to " +
          num(kSettleIterations * kMaxBudgetScale) + " from " + std::to_string(kFinestBudget) +
          " faces, as sqrt(faces) between, " + std::to_string(kDefaultMaxIter) + " otherwise)",
      [](PipelineOptions& o) -> std::optional<int>& { return o.contract.max_iter; },
      [](const PipelineOptions& o) { return *contraction_options(o).max_iter; }));
  t.push_back(choice_option<Collision>(
      "collision", {{"strict", Collision::Strict}, {"paper", Collision::Paper}}, "a mode",
      {kContract, Stage::Contract},
      "strict: triangles kept at clearance, no self-intersection; paper: net edges must not "
      "cross model faces",
      [](PipelineOptions& o) -> Collision& { return o.contract.collision; }));
  t.push_back(choice_option<Decimation>(
      "decimation",
      {{"auto", Decimation::Auto}, {"hull", Decimation::Hull}, {"model", Decimation::Model}},
      "a decimation", {kBudget, Stage::Net, with_budget},
      "how the face budget is reached: model (auto), collapses tested against the model, from "
      "the shell itself; hull, progressive hulls from the shell's contracted net (each collapse "
      "contains the cage it had; looser, with thinner triangles; where they stop above the "
      "budget, model goes on, and starts again from the shell where it stops too)",
      [](PipelineOptions& o) -> Decimation& { return o.decimation; }, decimation_of));
  t.push_back(auto_option<int>(
      "decimate-batch", 1, kMaxDecimateBatch, {kBudget, Stage::Decimate, with_budget},
      "edge collapses per step of the decimation to the budget (1: one at a time; auto: about "
      "20 steps in the viewer and with generate --verbose, else all at once); the cage is the "
      "same whatever it is",
      [](PipelineOptions& o) -> std::optional<int>& { return o.decimate_batch; },
      [](const PipelineOptions& o) {
        return decimate_batch(o, std::max(0, (shell_net_faces(o) - o.faces) / 2));
      }));
  t.push_back(whole_option(
      "settle-iterations", 0, 100000, {kBudget, Stage::Settle, with_budget},
      "most contraction iterations that settle the coarse cage after decimation and flips",
      [](PipelineOptions& o) -> int& { return o.settle_iterations; }));
  t.push_back(whole_option(
      "lower-rounds", 0, 100, {kBudget, Stage::Lower, with_budget},
      "rounds that bring the faces farthest from the model nearer after the settle: the "
      "farthest faces split, the new vertices moved down, other edges collapsed back to the "
      "budget; a round is kept only if the farthest point came nearer (0: none)",
      [](PipelineOptions& o) -> int& { return o.lower_rounds; }));
  t.push_back(toggle_option("validate", {kCage, Stage::Cage},
                            "run every check on the finished cage (closed, manifold, outward, "
                            "no self-intersection, no contact, the model inside)",
                            [](PipelineOptions& o) -> bool& { return o.validate; }));
  t.push_back(toggle_option("measure", {kCage, Stage::Cage},
                            "also measure the cage's distances to the model (Hausdorff both "
                            "ways, mean distance)",
                            [](PipelineOptions& o) -> bool& { return o.measure; }));
  return t;
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = make_table();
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

const std::vector<std::string>& option_sections() {
  static const std::vector<std::string> sections = {kTree, kNet, kContract, kBudget, kCage};
  return sections;
}

const OptionInfo& option_info(const std::string& name) {
  const Entry& e = find(name);
  return option_list()[&e - entries().data()];
}

void set_option(PipelineOptions& options, const std::string& name, const std::string& text) {
  find(name).set(options, text);
}

std::string get_option(const PipelineOptions& options, const std::string& name) {
  return find(name).get(options);
}

namespace {

// An option's value, or for an unset automatic one what it stands for.
std::string resolved(const Entry& e, const PipelineOptions& options) {
  const std::string value = e.get(options);
  return value == "auto" && e.effective ? e.effective(options) : value;
}

}  // namespace

std::string effective_option(const PipelineOptions& options, const std::string& name) {
  return resolved(find(name), options);
}

Stage first_stage_changed(const PipelineOptions& a, const PipelineOptions& b) {
  int first = kStageCount;
  for (const Entry& e : entries()) {
    const int stage = static_cast<int>(e.info.stage);
    // An automatic option's value may follow other options (the clearance follows the budget),
    // and whether it is set counts too.
    const auto value = [&e](const PipelineOptions& o) { return e.get(o) + "=" + resolved(e, o); };
    if (stage < first && value(a) != value(b)) first = stage;
  }
  return static_cast<Stage>(first);
}

void validate_options(const PipelineOptions& o) {
  if (o.faces > 0 && o.faces < kFewestCageFaces) {
    throw OptionError("faces: " + std::to_string(o.faces) + " is below " +
                      std::to_string(kFewestCageFaces) +
                      ", the fewest faces a closed cage has (0: no budget)");
  }
  if (o.contract.min_step > o.contract.step) {
    throw OptionError("min-step (" + num(o.contract.min_step) + ") must not exceed step (" +
                      num(o.contract.step) + ")");
  }
}

nlohmann::json options_to_json(const PipelineOptions& options, bool resolved_values) {
  nlohmann::json j = nlohmann::json::object();
  for (const Entry& e : entries()) {
    const std::string v = resolved_values ? resolved(e, options) : e.get(options);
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

bool parse_toggle(const std::string& name, const std::string& text) {
  if (text == "on" || text == "true" || text == "1" || text == "yes") return true;
  if (text == "off" || text == "false" || text == "0" || text == "no") return false;
  throw OptionError(name + ": '" + text + "' is not on/off (allowed: on, off, true, false)");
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
