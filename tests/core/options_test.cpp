// The option table: every option names the stage it affects and its range, and the one function
// that sets an option (behind the CLI's flags, the viewer's panel and script, and JSON files)
// accepts exactly that range.
#include "core/options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/errors.h"
#include "core/nested.h"

namespace autocage {
namespace {

std::string text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// A value of the option other than its default, that set_option accepts.
std::string another_value(const OptionInfo& info, const PipelineOptions& defaults) {
  const std::string now = get_option(defaults, info.name);
  switch (info.kind) {
    case OptionKind::Real:
    case OptionKind::Whole: {
      for (double v : {info.hi, info.lo, 0.5 * (info.lo + info.hi)}) {
        const std::string t =
            info.kind == OptionKind::Whole ? std::to_string(std::lround(v)) : text(v);
        PipelineOptions o = defaults;
        set_option(o, info.name, t);
        if (get_option(o, info.name) != now) return t;
      }
      break;
    }
    case OptionKind::Choice:
      for (const std::string& c : info.choices) {
        if (c != now) return c;
      }
      break;
    case OptionKind::Toggle:
      return now == "on" ? "off" : "on";
    case OptionKind::Text:
      return "octree:2";
  }
  ADD_FAILURE() << info.name << " has no other value";
  return now;
}

// The other automatic options are pinned to what they stand for, so that only the option's own
// effect counts (an automatic option may follow it: see the test after this one).
TEST(OptionTable, EveryOptionNamesTheFirstStageItAffects) {
  for (const OptionInfo& info : option_list()) {
    PipelineOptions defaults;
    for (const OptionInfo& other : option_list()) {
      if (other.automatic && other.name != info.name) {
        set_option(defaults, other.name, effective_option(PipelineOptions{}, other.name));
      }
    }
    PipelineOptions changed = defaults;
    set_option(changed, info.name, another_value(info, defaults));
    EXPECT_EQ(first_stage_changed(defaults, changed), info.stage) << info.name;
    EXPECT_EQ(first_stage_changed(changed, changed), static_cast<Stage>(kStageCount));
    EXPECT_EQ(&option_info(info.name), &info);
    EXPECT_FALSE(info.help.empty()) << info.name;
    EXPECT_NE(std::find(option_sections().begin(), option_sections().end(), info.section),
              option_sections().end())
        << info.name;
  }
}

// The automatic clearance follows the budget above kFineBudget faces, and the hull is grown by
// it: a budget that changes it drops the hull; one that does not, or a set clearance, keeps it.
TEST(OptionTable, TheBudgetDropsTheHullWhenTheClearanceFollowsIt) {
  PipelineOptions a;
  a.faces = kFineBudget;
  PipelineOptions b = a;
  b.faces = 4 * kFineBudget;
  EXPECT_DOUBLE_EQ(clearance_of(a), kClearance);
  EXPECT_DOUBLE_EQ(clearance_of(b), kClearance / 2);
  EXPECT_EQ(effective_option(b, "clearance"), text(kClearance / 2));
  EXPECT_EQ(first_stage_changed(a, b), Stage::Hull);
  b.faces = 100;
  EXPECT_DOUBLE_EQ(clearance_of(b), kClearance);
  EXPECT_EQ(first_stage_changed(a, b), Stage::Shell);
  a.clearance = b.clearance = kClearance;
  b.faces = 4 * kFineBudget;
  EXPECT_EQ(first_stage_changed(a, b), Stage::Shell);
  // Between, the clearance goes as 1 / sqrt(faces) and the contraction's cap as sqrt(faces).
  PipelineOptions c;
  c.faces = 1000;
  EXPECT_NEAR(clearance_of(c), kClearance * std::sqrt(300.0 / 1000), 1e-15);
  EXPECT_EQ(effective_option(c, "max-iter"), "22");
  c.faces = 100000;
  EXPECT_EQ(effective_option(c, "max-iter"), std::to_string(2 * kSettleIterations));
}

// The viewer's panel offers [lo, hi] for a number (its slider clamps to them) and the CLI's
// --name flag goes through set_option: both must take exactly that range.
TEST(OptionTable, TheRangeIsWhatSetOptionAccepts) {
  const PipelineOptions defaults;
  for (const OptionInfo& info : option_list()) {
    if (info.kind != OptionKind::Real && info.kind != OptionKind::Whole) continue;
    ASSERT_LT(info.lo, info.hi) << info.name;
    PipelineOptions o;
    const bool whole = info.kind == OptionKind::Whole;
    const auto as_text = [&](double v) { return whole ? std::to_string(std::lround(v)) : text(v); };
    EXPECT_NO_THROW(set_option(o, info.name, as_text(info.lo))) << info.name;
    EXPECT_EQ(std::stod(get_option(o, info.name)), info.lo) << info.name;
    EXPECT_NO_THROW(set_option(o, info.name, as_text(info.hi))) << info.name;
    EXPECT_EQ(std::stod(get_option(o, info.name)), info.hi) << info.name;
    const double below = whole ? info.lo - 1 : info.lo - std::max(1e-9, std::abs(info.lo) * 1e-6);
    const double above = whole ? info.hi + 1 : info.hi * (1 + 1e-6);
    EXPECT_THROW(set_option(o, info.name, as_text(below)), OptionError) << info.name;
    EXPECT_THROW(set_option(o, info.name, as_text(above)), OptionError) << info.name;
    // The default, and what an automatic option stands for, lie in the range.
    const double shown = std::stod(effective_option(defaults, info.name));
    if (!(info.automatic && get_option(defaults, info.name) == "auto")) {
      EXPECT_GE(shown, info.lo) << info.name;
      EXPECT_LE(shown, info.hi) << info.name;
    }
    EXPECT_EQ(info.automatic, info.allowed.rfind("auto or ", 0) == 0) << info.name;
    if (info.automatic) {
      EXPECT_NO_THROW(set_option(o, info.name, "auto"));
      EXPECT_EQ(get_option(o, info.name), "auto");
    } else {
      EXPECT_THROW(set_option(o, info.name, "auto"), OptionError) << info.name;
    }
  }
}

TEST(OptionTable, AFaceBudgetBelowATetrahedronsIsRefused) {
  // A closed cage has 4 faces at least: 1 to 3 cannot be met and say so, alone or in a list.
  for (int faces : {0, 4, 5, 300}) {
    PipelineOptions o;
    o.faces = faces;
    EXPECT_NO_THROW(validate_options(o)) << faces;
  }
  for (int faces : {1, 2, 3}) {
    PipelineOptions o;
    o.faces = faces;
    EXPECT_THROW(validate_options(o), OptionError) << faces;
  }
  EXPECT_THROW(parse_face_budgets("300,100,3"), OptionError);
  EXPECT_EQ(parse_face_budgets("300,100,4"), (std::vector<int>{300, 100, 4}));
}

TEST(OptionTable, AutomaticOptionsShowThePipelinesChoice) {
  PipelineOptions o;
  EXPECT_EQ(get_option(o, "attraction"), "auto");
  EXPECT_EQ(effective_option(o, "attraction"), "1");
  EXPECT_EQ(effective_option(o, "net"), "hull");
  EXPECT_EQ(effective_option(o, "max-iter"), std::to_string(kDefaultMaxIter));
  set_option(o, "faces", "300");
  EXPECT_EQ(effective_option(o, "decimation"), "model");
  EXPECT_EQ(effective_option(o, "attraction"), "30");
  EXPECT_EQ(effective_option(o, "shell-pieces"), "12");
  EXPECT_EQ(effective_option(o, "net"), "shell");
  set_option(o, "decimation", "hull");
  EXPECT_EQ(effective_option(o, "attraction"), "10");
  EXPECT_EQ(effective_option(o, "max-iter"), std::to_string(kSettleIterations));
  EXPECT_EQ(effective_option(o, "shell-faces"), "1200");
  set_option(o, "shell-faces", "900");
  EXPECT_EQ(effective_option(o, "shell-faces"), "900");
  EXPECT_EQ(*o.shell_faces, 900);
}

TEST(OptionTable, TogglesTakeOnOff) {
  PipelineOptions o;
  for (const char* on : {"on", "true", "yes", "1"}) {
    set_option(o, "measure", on);
    EXPECT_TRUE(o.measure);
    set_option(o, "measure", "off");
    EXPECT_FALSE(o.measure);
  }
  EXPECT_THROW(set_option(o, "measure", "maybe"), OptionError);
}

}  // namespace
}  // namespace autocage
