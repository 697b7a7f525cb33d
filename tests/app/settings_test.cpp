// The pipeline options by name: every name sets its field, bad values are refused, and the JSON
// of the report names the options so that set_option can read them back.
#include <gtest/gtest.h>

#include "app/settings.h"
#include "core/errors.h"

namespace autocage::app {
namespace {

TEST(Settings, EveryNameSetsItsField) {
  PipelineOptions o;
  set_option(o, "bv", "obb");
  EXPECT_EQ(o.bv.type, BvType::Obb);
  set_option(o, "subdiv", "2");
  EXPECT_EQ(o.net.subdiv_levels, 2);
  set_option(o, "target-edge", "0.1");
  EXPECT_DOUBLE_EQ(o.net.target_edge, 0.1);
  set_option(o, "remesh", "off");
  EXPECT_FALSE(o.net.remesh);
  set_option(o, "remesh-iter", "3");
  EXPECT_EQ(o.net.remesh_iterations, 3);
  set_option(o, "step", "0.01");
  EXPECT_DOUBLE_EQ(o.contract.step, 0.01);
  set_option(o, "min-step", "0.002");
  EXPECT_DOUBLE_EQ(o.contract.min_step, 0.002);
  set_option(o, "threshold", "1e-3");
  EXPECT_DOUBLE_EQ(o.contract.threshold, 1e-3);
  set_option(o, "patience", "4");
  EXPECT_EQ(o.contract.patience, 4);
  set_option(o, "alpha", "2.5");
  EXPECT_DOUBLE_EQ(o.contract.alpha, 2.5);
  set_option(o, "clearance", "0.01");
  EXPECT_DOUBLE_EQ(o.contract.clearance, 0.01);
  set_option(o, "max-iter", "50");
  EXPECT_EQ(o.contract.max_iter, 50);
  set_option(o, "collision", "paper");
  EXPECT_EQ(o.contract.collision, Collision::Paper);
  set_option(o, "split", "octree:2");
  EXPECT_EQ(o.tree.split.str(), SplitPlan::parse("octree:2").str());
}

TEST(Settings, RefusesBadValuesAndLeavesTheOptionsAlone) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"bv", "sphere"},     {"subdiv", "-2"},    {"subdiv", "1.5"},   {"target-edge", "0"},
      {"remesh", "maybe"},  {"step", "fast"},    {"step", "nan"},     {"step", "-0.1"},
      {"max-iter", "-1"},   {"alpha", "0"},      {"collision", "no"}, {"split", ""},
      {"no-such-option", "1"}, {"threshold", "0.5x"}};
  for (const auto& [name, value] : bad) {
    PipelineOptions o;
    EXPECT_THROW(set_option(o, name, value), OptionError) << name << " " << value;
    EXPECT_EQ(options_to_json(o), options_to_json(PipelineOptions{})) << name << " " << value;
  }
}

TEST(Settings, JsonNamesEveryOptionAndReadsBack) {
  PipelineOptions o;
  set_option(o, "bv", "obb");
  set_option(o, "remesh", "off");
  set_option(o, "step", "0.0125");
  set_option(o, "max-iter", "77");
  set_option(o, "collision", "paper");
  const nlohmann::json j = options_to_json(o);
  EXPECT_EQ(j.size(), option_names().size());
  PipelineOptions back;
  for (const std::string& name : option_names()) {
    ASSERT_TRUE(j.contains(name)) << name;
    const nlohmann::json& value = j[name];
    set_option(back, name, value.is_string() ? value.get<std::string>() : value.dump());
  }
  EXPECT_EQ(options_to_json(back), j);
}

}  // namespace
}  // namespace autocage::app
