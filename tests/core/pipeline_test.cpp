#include "core/pipeline.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/check.h"
#include "core/errors.h"
#include "core/mesh_io.h"
#include "core/options.h"
#include "core/report.h"
#include "test_meshes.h"

namespace autocage {
namespace {

// A coarse net keeps these tests quick; the defaults are exercised by the CLI tests.
PipelineOptions quick_options() {
  PipelineOptions o;
  o.net.target_edge = 0.12;
  return o;
}

TEST(Pipeline, StagesRunInOrder) {
  Pipeline p(test::make_torus(1.0, 0.35, 32, 16), quick_options());
  EXPECT_EQ(p.state().stage, Stage::Model);
  Stage last = Stage::Model;
  while (!p.done()) {
    const StepReport r = p.step();
    EXPECT_GE(static_cast<int>(r.stage), static_cast<int>(last));
    EXPECT_FALSE(r.summary.empty());
    last = r.stage;
  }
  const PipelineState& s = p.state();
  ASSERT_TRUE(s.tree && s.hull && s.net && s.cage);
  EXPECT_GT(s.contract.iteration, 0);
  EXPECT_EQ(s.cage->F, s.net->F);  // the contraction keeps the net's connectivity
  // The BV contains the model; the leaves partition its vertices.
  size_t in_leaves = 0;
  for (int leaf : s.tree->leaves) in_leaves += s.tree->nodes[leaf].vertices.size();
  EXPECT_EQ(in_leaves, p.model().V.size());
  for (const Vec3& v : p.model().V) EXPECT_TRUE(s.bv.contains(v, 1e-9 * p.diagonal()));
}

TEST(Pipeline, StepsEndWhereRunEnds) {
  const Mesh model = test::make_l_shape();
  Pipeline stepped(model, quick_options()), ran(model, quick_options());
  while (!stepped.done()) stepped.step();
  ran.run();
  EXPECT_EQ(stepped.history_size(), ran.history_size());
  EXPECT_EQ(stepped.state().cage->V, ran.state().cage->V);
}

TEST(Pipeline, EnergyFallsAndTheCageIsValid) {
  Pipeline p(read_mesh(AUTOCAGE_ASSETS "/bunny.obj"), quick_options());
  p.run();
  std::vector<double> energies;
  for (size_t i = 1; i < p.history_size(); ++i) {
    if (p.report(i).stage == Stage::Contract) energies.push_back(p.report(i).energy);
  }
  ASSERT_GT(energies.size(), 5u);
  EXPECT_LT(energies.back(), 0.8 * energies.front());
  const CageCheck c = check_cage(p.model(), *p.state().cage);
  EXPECT_TRUE(c.valid()) << c.reason;
  EXPECT_LT(c.faces, static_cast<int>(p.model().F.size()));
  // Tighter than the hull it started from.
  EXPECT_LT(signed_volume(*p.state().cage), 0.7 * signed_volume(*p.state().hull));
  const auto report = pipeline_report(p);
  const auto& stages = report["stages"];
  const auto contract = std::find_if(stages.begin(), stages.end(),
                                     [](const auto& e) { return e["name"] == "contract"; });
  ASSERT_NE(contract, stages.end());
  EXPECT_EQ((*contract)["record"].size(), energies.size());
  EXPECT_EQ(report["parameters"]["split"], "y,y,x,x");
}

TEST(Pipeline, FaceBudgetGivesAValidCageNearTheBudget) {
  PipelineOptions o = quick_options();
  o.net.target_edge = 0.08;
  o.faces = 200;
  o.shell_faces = 400;
  Pipeline p(read_mesh(AUTOCAGE_ASSETS "/cow.off"), o);
  p.run();
  const CageCheck c = check_cage(p.model(), *p.state().cage);
  EXPECT_TRUE(c.valid()) << c.reason;
  EXPECT_LE(c.faces, 220);
  EXPECT_GE(c.faces, 180);
}

TEST(Pipeline, AutoNetIsTheHullWithoutABudgetAndTheShellWithOne) {
  PipelineOptions o;
  EXPECT_EQ(net_source(o), NetSource::Hull);
  EXPECT_EQ(contraction_options(o).attraction, kHullAttraction);
  PipelineOptions b = o;
  b.faces = 300;
  EXPECT_EQ(net_source(b), NetSource::Shell);
  EXPECT_EQ(contraction_options(b).attraction, kShellAttraction);
  EXPECT_EQ(shell_net_faces(b), 1200);
  // The budget first affects the shell (its pieces), whichever net the run takes.
  EXPECT_EQ(first_stage_changed(o, b), Stage::Shell);
  b.source = NetSource::Hull;
  set_option(b, "attraction", "2");
  EXPECT_EQ(contraction_options(b).attraction, 2.0);
  EXPECT_EQ(get_option(b, "attraction"), "2");
  set_option(b, "attraction", "auto");
  EXPECT_EQ(contraction_options(b).attraction, kHullAttraction);
  EXPECT_THROW(set_option(b, "net", "sphere"), OptionError);
}

TEST(Pipeline, ShellNetGivesATighterValidCageThanTheHullNet) {
  // The cow's legs: the hull's net bridges them, the shell's starts between them. At 300 faces
  // the shell's cage measured 0.93 of the hull's volume and 0.92 of its Hausdorff distance.
  const Mesh cow = read_mesh(AUTOCAGE_ASSETS "/cow.off");
  double volume[2], hausdorff[2];
  for (NetSource source : {NetSource::Hull, NetSource::Shell}) {
    PipelineOptions o;
    o.source = source;
    o.faces = 300;
    Pipeline p(cow, o);
    p.run();
    ASSERT_TRUE(p.done());
    EXPECT_EQ(static_cast<bool>(p.state().shell), source == NetSource::Shell);
    const CageCheck c = check_cage(p.model(), *p.state().cage);
    EXPECT_TRUE(c.valid()) << c.reason;
    EXPECT_LE(c.faces, 300);
    EXPECT_GE(c.faces, 270);
    volume[source == NetSource::Shell] = c.cage_volume;
    hausdorff[source == NetSource::Shell] = c.hausdorff_cage_to_model;
  }
  EXPECT_LT(volume[1], 0.97 * volume[0]) << volume[1] << " against " << volume[0];
  EXPECT_LT(hausdorff[1], hausdorff[0]) << hausdorff[1] << " against " << hausdorff[0];
}

TEST(Pipeline, ManySeparatePiecesStillGetTheBudget) {
  // 27 separate balls: 27 cages of 11 faces cannot be made (each stalls near 12, with spikes
  // reaching 0.4 of the diagonal out), so the shell joins the balls first.
  PipelineOptions o;
  o.faces = 300;
  Pipeline p(test::make_ball_lattice(3, 3.0), o);
  p.run();
  ASSERT_TRUE(p.done());
  EXPECT_GT(p.state().shell_stats.closing, 0);
  const CageCheck c = check_cage(p.model(), *p.state().cage);
  EXPECT_TRUE(c.valid()) << c.reason;
  EXPECT_GE(c.faces, 270);
  EXPECT_LE(c.faces, 330);
  EXPECT_LT(c.hausdorff_cage_to_model, 0.15);
}

TEST(Pipeline, BackAndForthReplaysTheHistory) {
  Pipeline p(test::make_uv_sphere(Vec3::Zero(), 1.0, 10), quick_options());
  p.run_to(Stage::Contract);
  for (int i = 0; i < 3; ++i) p.step();
  const auto cage = p.state().cage;
  const size_t at = p.cursor();
  const uint64_t rev = p.revision();
  ASSERT_TRUE(p.back());
  EXPECT_NE(p.revision(), rev);
  EXPECT_NE(p.state().cage, cage);
  p.step();
  EXPECT_EQ(p.cursor(), at);
  EXPECT_EQ(p.state().cage, cage);  // replayed, not recomputed
  p.seek(0);
  EXPECT_EQ(p.state().stage, Stage::Model);
}

TEST(Pipeline, ChangingAnOptionDropsTheLaterStages) {
  Pipeline p(test::make_uv_sphere(Vec3::Zero(), 1.0, 10), quick_options());
  p.run_to(Stage::Net);
  PipelineOptions o = p.options();
  o.clearance *= 2;  // the hull is inflated by the clearance
  p.set_options(o);
  EXPECT_EQ(p.state().stage, Stage::Tree);
  EXPECT_EQ(p.history_size(), 3u);
  o.bv.type = BvType::Obb;
  p.set_options(o);
  EXPECT_EQ(p.state().stage, Stage::Model);
}

TEST(Pipeline, RefusesUnusableModels) {
  EXPECT_THROW(Pipeline(Mesh{}), InputError);
  Mesh nan = test::make_box(Vec3::Zero(), Vec3::Ones());
  nan.V[0].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Pipeline{nan}, InputError);
}

TEST(Options, ByNameWithRanges) {
  PipelineOptions o;
  set_option(o, "step", "0.002");
  EXPECT_DOUBLE_EQ(o.contract.step, 0.002);
  set_option(o, "split", "octree:2");
  EXPECT_EQ(o.tree.split.str(), "octree:2");
  set_option(o, "collision", "paper");
  EXPECT_EQ(o.contract.collision, Collision::Paper);
  EXPECT_THROW(set_option(o, "step", "-1"), OptionError);
  EXPECT_THROW(set_option(o, "step", "abc"), OptionError);
  EXPECT_THROW(set_option(o, "faces", "1.5"), OptionError);
  EXPECT_THROW(set_option(o, "split", "w,w"), OptionError);
  EXPECT_THROW(set_option(o, "nonsense", "1"), OptionError);
  try {
    set_option(o, "clearance", "5");
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("allowed"), std::string::npos);
  }
}

TEST(Options, JsonRoundTrip) {
  PipelineOptions o;
  set_option(o, "bv", "obb");
  set_option(o, "faces", "300");
  set_option(o, "threshold", "0.001");
  set_option(o, "net", "shell");
  set_option(o, "shell-cell", "0.02");
  const PipelineOptions back = options_from_json(options_to_json(o));
  EXPECT_EQ(options_to_json(back), options_to_json(o));
  EXPECT_THROW(options_from_json(nlohmann::json::parse(R"({"step": "x"})")), OptionError);
  EXPECT_THROW(options_from_json(nlohmann::json::parse(R"({"min-step": 0.05, "step": 0.01})")),
               OptionError);
  EXPECT_THROW(options_from_json(nlohmann::json::parse("[1, 2]")), OptionError);
}

}  // namespace
}  // namespace autocage
