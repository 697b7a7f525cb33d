#include "app/settings.h"

#include <cmath>
#include <limits>

#include "core/errors.h"

namespace autocage::app {

namespace {

double parse_real(const std::string& name, const std::string& text, double lo, double hi) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) {
    throw OptionError(name + ": '" + text + "' is not a number");
  }
  if (v < lo || v > hi) {
    throw OptionError(name + ": " + text + " is outside [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
  }
  return v;
}

int parse_whole(const std::string& name, const std::string& text, int lo, int hi) {
  const double v = parse_real(name, text, lo, hi);
  if (v != std::floor(v)) throw OptionError(name + ": '" + text + "' is not a whole number");
  return static_cast<int>(v);
}

bool parse_switch(const std::string& name, const std::string& text) {
  if (text == "on" || text == "true" || text == "1") return true;
  if (text == "off" || text == "false" || text == "0") return false;
  throw OptionError(name + ": '" + text + "' is not on or off");
}

constexpr double kBig = 1e6;

}  // namespace

const std::vector<std::string>& option_names() {
  static const std::vector<std::string> names = {
      "bv",    "split",    "subdiv",    "target-edge", "remesh",    "remesh-iter", "step",
      "min-step", "threshold", "patience", "alpha",    "clearance", "max-iter",    "collision"};
  return names;
}

const char* bv_type_name(BvType type) { return type == BvType::Obb ? "obb" : "aabb"; }
const char* collision_name(Collision mode) {
  return mode == Collision::Paper ? "paper" : "strict";
}

void set_option(PipelineOptions& o, const std::string& name, const std::string& value) {
  if (name == "bv") {
    if (value == "aabb") {
      o.bv.type = BvType::Aabb;
    } else if (value == "obb") {
      o.bv.type = BvType::Obb;
    } else {
      throw OptionError("bv: '" + value + "' is not aabb or obb");
    }
  } else if (name == "split") {
    o.tree.split = SplitPlan::parse(value);
  } else if (name == "subdiv") {
    o.net.subdiv_levels = parse_whole(name, value, -1, 8);
  } else if (name == "target-edge") {
    o.net.target_edge = parse_real(name, value, 1e-4, 10);
  } else if (name == "remesh") {
    o.net.remesh = parse_switch(name, value);
  } else if (name == "remesh-iter") {
    o.net.remesh_iterations = parse_whole(name, value, 0, 1000);
  } else if (name == "step") {
    o.contract.step = parse_real(name, value, 1e-6, 1);
  } else if (name == "min-step") {
    o.contract.min_step = parse_real(name, value, 1e-7, 1);
  } else if (name == "threshold") {
    o.contract.threshold = parse_real(name, value, 0, 1);
  } else if (name == "patience") {
    o.contract.patience = parse_whole(name, value, 1, 100000);
  } else if (name == "alpha") {
    o.contract.alpha = parse_real(name, value, 1e-12, kBig);
  } else if (name == "clearance") {
    o.contract.clearance = parse_real(name, value, 0, 1);
  } else if (name == "max-iter") {
    o.contract.max_iter = parse_whole(name, value, 0, 10000000);
  } else if (name == "collision") {
    if (value == "strict") {
      o.contract.collision = Collision::Strict;
    } else if (value == "paper") {
      o.contract.collision = Collision::Paper;
    } else {
      throw OptionError("collision: '" + value + "' is not strict or paper");
    }
  } else {
    std::string list;
    for (const std::string& n : option_names()) list += (list.empty() ? "" : ", ") + n;
    throw OptionError("unknown option '" + name + "' (options: " + list + ")");
  }
}

nlohmann::json options_to_json(const PipelineOptions& o) {
  return {{"bv", bv_type_name(o.bv.type)},
          {"split", o.tree.split.str()},
          {"subdiv", o.net.subdiv_levels},
          {"target-edge", o.net.target_edge},
          {"remesh", o.net.remesh},
          {"remesh-iter", o.net.remesh_iterations},
          {"step", o.contract.step},
          {"min-step", o.contract.min_step},
          {"threshold", o.contract.threshold},
          {"patience", o.contract.patience},
          {"alpha", o.contract.alpha},
          {"clearance", o.contract.clearance},
          {"max-iter", o.contract.max_iter},
          {"collision", collision_name(o.contract.collision)}};
}

nlohmann::json report_to_json(const StepReport& r) {
  return {{"stage", stage_name(r.stage)}, {"iteration", r.iteration}, {"energy", r.energy},
          {"moved", r.moved},             {"rejected", r.rejected},   {"max_move", r.max_move},
          {"step", r.step},               {"seconds", r.seconds},     {"summary", r.summary}};
}

}  // namespace autocage::app
