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

// The run ended, with a valid cage of exactly `faces` faces.
void expect_valid_at(const Pipeline& p, int faces) {
  ASSERT_TRUE(p.done());
  const CageCheck c = check_cage(p.model(), *p.state().cage);
  EXPECT_TRUE(c.valid()) << faces << ": " << c.reason;
  EXPECT_EQ(c.faces, faces);
}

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
  // What the automatic options stood for: the pipeline's own figures.
  EXPECT_EQ(report["parameters"]["clearance"], "auto");
  EXPECT_DOUBLE_EQ(report["parameters_used"]["clearance"].get<double>(), clearance_of(p.options()));
  EXPECT_EQ(report["parameters_used"]["max-iter"].get<int>(),
            *contraction_options(p.options()).max_iter);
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
  // The model-aware decimation takes the shell itself: its settle is the only contraction.
  EXPECT_EQ(contraction_options(b).attraction, kModelDecimationAttraction);
  b.decimation = Decimation::Hull;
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

TEST(Pipeline, AFinerBudgetKeepsASmallerClearanceAndSitsNearer) {
  // The fandisk's flat faces sit at the clearance: at 1000 faces the automatic clearance (0.00137
  // of the diagonal) and its 22 iterations measured 0.972 of the volume with 0.0025 and 12.
  const Mesh fandisk = read_mesh(AUTOCAGE_ASSETS "/fandisk.off");
  CageCheck checks[2];
  for (bool automatic : {false, true}) {
    PipelineOptions o;
    o.faces = 1000;
    o.measure = true;
    if (!automatic) {
      o.clearance = kClearance;
      o.contract.max_iter = kSettleIterations;
    }
    Pipeline p(fandisk, o);
    p.run();
    ASSERT_TRUE(p.done());
    ASSERT_TRUE(p.state().check);
    checks[automatic] = *p.state().check;
    EXPECT_TRUE(checks[automatic].valid()) << checks[automatic].reason;
    EXPECT_EQ(checks[automatic].faces, 1000);
    // No nearer than the clearance it kept.
    EXPECT_GE(checks[automatic].min_distance, clearance_of(o) * p.diagonal() * (1 - 1e-9));
  }
  const double diagonal = checks[0].diagonal;
  EXPECT_LT(checks[1].min_distance, kClearance * diagonal);
  EXPECT_LT(checks[1].cage_volume, 0.99 * checks[0].cage_volume)
      << checks[1].cage_volume << " against " << checks[0].cage_volume;
  EXPECT_LT(checks[1].mean_distance_cage_to_model, checks[0].mean_distance_cage_to_model);
}

// At 100 faces the least added volume put one of the cow's vertices 0.245 of the diagonal beyond
// the hull, under the feet: the spike that set the cage's Hausdorff distance (0.240). The hull
// decimation keeps every new vertex within kHullMargin of the hull.
TEST(Pipeline, TheHullDecimationKeepsNearTheHull) {
  PipelineOptions o;
  o.faces = 100;
  Pipeline p(read_mesh(AUTOCAGE_ASSETS "/cow.off"), o);
  p.run_to(Stage::Decimate);
  bool checked = false;
  while (p.state().stage == Stage::Decimate && !p.done()) {
    const Mesh decimated = *p.state().cage;
    p.step();
    if (p.state().stage == Stage::Decimate) continue;
    checked = true;
    ASSERT_TRUE(p.state().hull);
    const Mesh& hull = *p.state().hull;
    double beyond = 0;
    for (const Vec3& x : decimated.V) {
      for (const Tri& t : hull.F) {
        const Vec3 n = (hull.V[t[1]] - hull.V[t[0]]).cross(hull.V[t[2]] - hull.V[t[0]]);
        if (n.norm() > 0) beyond = std::max(beyond, n.normalized().dot(x - hull.V[t[0]]));
      }
    }
    EXPECT_EQ(decimated.F.size(), 100u);
    EXPECT_LE(beyond, kHullMargin * p.diagonal() * (1 + 1e-9));
  }
  EXPECT_TRUE(checked);
  p.run();
  ASSERT_TRUE(p.state().check);
  EXPECT_TRUE(p.state().check->valid()) << p.state().check->reason;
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

TEST(Pipeline, TrianglesWithNoAreaAreWrappedToo) {
  // Four triangles, two of them segments (two corners at the origin) and one a point: the shell
  // and the decimation must see the segments where they are (their nearest point is on them,
  // not at an end), or the cage passes through them.
  Mesh m;
  m.V = {{0, 0, 0},
         {0, 0, 0},
         {-0.338, -1.850, -1.755},
         {-0.867, 1.181, 0.577},
         {0.447, -0.630, -0.472},
         {0.040, 0.264, -1.526},
         {-0.717, -0.774, 1.305},
         {-0.551, -0.825, 0.808},
         {0, 0, 0},
         {1.875, -0.091, 0.130},
         {0, 0, 0},
         {0, 0, 0},
         {0.3, 0.3, 0.3},
         {0.3, 0.3, 0.3},
         {0.3, 0.3, 0.3}};
  m.F = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {9, 10, 11}, {12, 13, 14}};
  for (int faces : {40, 300}) {
    PipelineOptions o;
    o.faces = faces;
    Pipeline p(m, o);
    p.run();
    expect_valid_at(p, faces);
  }
}

TEST(Pipeline, ACageWithFewerFacesThanTheBudgetIsSplitUpToIt) {
  // A coarse shell (180 faces on a grid of 0.2) and the hull's net (900 faces) have fewer faces
  // than their budgets: split 1:4 first, they are decimated to the budget exactly.
  const Mesh cow = read_mesh(AUTOCAGE_ASSETS "/cow.off");
  PipelineOptions coarse;
  coarse.faces = 300;
  coarse.shell.cell = 0.2;
  PipelineOptions hull;
  hull.faces = 2000;
  hull.source = NetSource::Hull;
  for (const PipelineOptions& o : {coarse, hull}) {
    Pipeline p(cow, o);
    p.run();
    expect_valid_at(p, o.faces);
    EXPECT_GE(p.state().decimate_splits, 1) << o.faces;
    EXPECT_GE(p.state().decimate_from, o.faces);
  }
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
  o.clearance = 2 * clearance_of(o);  // the hull is inflated by the clearance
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

// The stages a run makes, one entry per stage in the order the steps made them.
std::vector<Stage> stages_made(const Pipeline& p) {
  std::vector<Stage> out;
  for (size_t i = 0; i < p.history_size(); ++i) {
    if (out.empty() || out.back() != p.report(i).stage) out.push_back(p.report(i).stage);
  }
  return out;
}

std::vector<std::string> names(const std::vector<Stage>& stages) {
  std::vector<std::string> out;
  for (Stage s : stages) out.push_back(stage_name(s));
  return out;
}

TEST(Pipeline, AutoDecimationIsTheModelAwareOne) {
  PipelineOptions o;
  for (int faces : {20, 100, 300, 1000}) {
    o.faces = faces;
    EXPECT_EQ(decimation_of(o), Decimation::Model) << faces;
  }
  // From the shell itself: no net, no contraction.
  EXPECT_EQ(names(stage_path(o)),
            (std::vector<std::string>{"model", "bv", "tree", "hull", "shell", "decimate", "flip",
                                      "settle", "cage"}));
  for (Decimation chosen : {Decimation::Hull, Decimation::Model}) {
    o.decimation = chosen;
    EXPECT_EQ(decimation_of(o), chosen);
  }
}

// The progressive hull stops at 32 faces on the cow: there two faces of every star face apart,
// and no point lies outside all their planes. The model-aware decimation, whose collapses may
// move inward, takes the cage from there to the budget.
TEST(Pipeline, TheModelAwareDecimationGoesOnWhereTheProgressiveHullStops) {
  const Mesh cow = read_mesh(AUTOCAGE_ASSETS "/cow.off");
  for (int budget : {100, 30}) {
    PipelineOptions o;
    o.faces = budget;
    o.decimation = Decimation::Hull;
    o.min_angle_deg = 3;  // where the progressive hull stops at 32 faces
    Pipeline p(cow, o);
    p.run();
    ASSERT_TRUE(p.state().check);
    EXPECT_TRUE(p.state().check->valid()) << p.state().check->reason;
    EXPECT_EQ(static_cast<int>(p.state().cage->F.size()), budget);
    const PipelineState* decimated = nullptr;
    for (size_t i = 0; i < p.history_size(); ++i) {
      if (p.history(i).stage == Stage::Decimate) decimated = &p.history(i);
    }
    ASSERT_NE(decimated, nullptr);
    // Only where the progressive hull stopped; every collapse counted, of both.
    EXPECT_EQ(decimated->model_decimated, budget < 32) << budget;
    EXPECT_EQ(decimated->decimate_stats.collapses, (decimated->decimate_from - budget) / 2);
    if (decimated->model_decimated) {
      EXPECT_GT(decimated->model_decimate_stats.collapses, 0);
      EXPECT_LT(decimated->model_decimate_stats.collapses, decimated->decimate_stats.collapses);
    }
  }
}

TEST(Pipeline, TheModelAwareDecimationStartsAgainFromTheShellWhereItStopsToo) {
  // At 20 faces and 10 degrees the progressive hull of the knot split 1:4 stops above the
  // budget, and the model-aware decimation from that cage does too: every star of it too coarse
  // to lose an edge. From the shell it reaches 20.
  const Mesh knot = subdivide_midpoint(read_mesh(AUTOCAGE_ASSETS "/knot.off"));
  PipelineOptions o;
  o.faces = 20;
  o.decimation = Decimation::Hull;
  o.min_angle_deg = 10;
  Pipeline p(knot, o);
  p.run();
  ASSERT_TRUE(p.state().check);
  EXPECT_TRUE(p.state().check->valid()) << p.state().check->reason;
  EXPECT_EQ(p.state().cage->F.size(), 20u);
  const PipelineState* decimated = nullptr;
  for (size_t i = 0; i < p.history_size(); ++i) {
    if (p.history(i).stage == Stage::Decimate) decimated = &p.history(i);
  }
  ASSERT_NE(decimated, nullptr);
  ASSERT_TRUE(decimated->shell);
  // The stage's figures are those of the decimation that made the cage, from the shell.
  EXPECT_TRUE(decimated->model_decimated);
  EXPECT_EQ(decimated->decimate_from, static_cast<int>(decimated->shell->F.size()));
  EXPECT_EQ(decimated->decimate_stats.collapses, (decimated->decimate_from - 20) / 2);
  EXPECT_EQ(decimated->model_decimate_stats.collapses, decimated->decimate_stats.collapses);
}

TEST(Pipeline, AFinerBudgetGetsAFinerShellAndANearerCage) {
  // Above 1000 faces the shell's cells shrink with the budget's edges. At 3000 faces the bunny's
  // cage was no nearer than at 1000 (Hausdorff 0.045 and 0.044: the shell of 1/40 cells, 5116
  // faces, barely decimated); now 0.011.
  const Mesh bunny = read_mesh(AUTOCAGE_ASSETS "/bunny.obj");
  double hausdorff[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    PipelineOptions o;
    o.faces = i == 0 ? 1000 : 3000;
    o.measure = true;
    Pipeline p(bunny, o);
    p.run();
    ASSERT_TRUE(p.state().check);
    EXPECT_TRUE(p.state().check->valid()) << p.state().check->reason;
    EXPECT_EQ(p.state().check->faces, o.faces);
    hausdorff[i] = p.state().check->hausdorff_cage_to_model;
    const PipelineState* shell = nullptr;
    for (size_t k = 0; k < p.history_size(); ++k) {
      if (p.history(k).stage == Stage::Shell) shell = &p.history(k);
    }
    ASSERT_NE(shell, nullptr);
    EXPECT_NEAR(shell->shell_stats.cell, shell_cell_of(o), 1e-12);
    EXPECT_GE(shell->shell->F.size(), 2u * o.faces);
  }
  EXPECT_LT(hausdorff[1], 0.5 * hausdorff[0]);
}

TEST(Pipeline, PartsFarApartStillGetTheBudget) {
  // Two balls 150 diameters apart: at 1/40 of the diagonal a cell is almost four balls wide, and
  // the shell had 96 faces for a budget of 300. Its cell is halved until it has twice the
  // budget's faces.
  Mesh model = test::make_uv_sphere(Vec3(-150, 0, 0), 1.0, 12);
  const Mesh far = test::make_uv_sphere(Vec3(150, 0, 0), 1.0, 12);
  const int base = static_cast<int>(model.V.size());
  model.V.insert(model.V.end(), far.V.begin(), far.V.end());
  for (const Tri& t : far.F) model.F.push_back({t[0] + base, t[1] + base, t[2] + base});
  PipelineOptions o;
  o.faces = 300;
  Pipeline p(model, o);
  p.run();
  ASSERT_TRUE(p.state().check);
  EXPECT_TRUE(p.state().check->valid()) << p.state().check->reason;
  EXPECT_EQ(p.state().check->faces, 300);
  const PipelineState* shell = nullptr;
  for (size_t k = 0; k < p.history_size(); ++k) {
    if (p.history(k).stage == Stage::Shell) shell = &p.history(k);
  }
  ASSERT_NE(shell, nullptr);
  EXPECT_GE(shell->shell->F.size(), 600u);
  EXPECT_LT(shell->shell_stats.cell, shell_cell_of(o));
  EXPECT_EQ(shell->shell_stats.components, 2);
}

// Where no collapse is left above the budget (triangles of 30 degrees or more are asked for at
// 12 faces), the cage is the model's bounding box split to the budget, and valid; below 12 faces
// the cage stays above the budget.
TEST(Pipeline, WhereNoCollapseIsLeftTheBoundingBoxMeetsTheBudget) {
  const Mesh cow = read_mesh(AUTOCAGE_ASSETS "/cow.off");
  for (int budget : {12, 16, 10}) {
    PipelineOptions o;
    o.faces = budget;
    o.min_angle_deg = 30;
    Pipeline p(cow, o);
    p.run();
    ASSERT_TRUE(p.state().check);
    EXPECT_TRUE(p.state().check->valid()) << p.state().check->reason;
    const PipelineState* decimated = nullptr;
    for (size_t i = 0; i < p.history_size(); ++i) {
      if (p.history(i).stage == Stage::Decimate) decimated = &p.history(i);
    }
    ASSERT_NE(decimated, nullptr);
    // Below kBoxFaces a polyhedron around the box stands for it.
    EXPECT_TRUE(decimated->box_cage) << budget;
    EXPECT_EQ(static_cast<int>(p.state().cage->F.size()), budget);
    const nlohmann::json report = pipeline_report(p);
    bool reported = false;
    for (const auto& stage : report["stages"]) {
      if (stage["name"] == "decimate") reported = stage["bounding_box"].get<bool>();
    }
    EXPECT_TRUE(reported) << budget;
  }
}

TEST(Pipeline, BudgetsOfFourToTenFacesAreMetAroundSpreadOutParts) {
  // 27 balls apart: from 4 to 10 faces no decimation gets there; a tetrahedron or a bipyramid
  // around the grown box does, and is valid.
  const Mesh balls = test::make_ball_lattice(3, 3.0);
  for (int budget : {4, 6, 8, 10}) {
    PipelineOptions o;
    o.faces = budget;
    Pipeline p(balls, o);
    p.run();
    expect_valid_at(p, budget);
  }
}

// At a dozen faces the cow's decimated cage takes more volume than the cow's box grown as the hull
// is (1.33 times), and reaches as far from the cow as the box's corners: the cage is that box,
// split to the budget and settled. At 30 faces the decimated cage takes less, and stays.
TEST(Pipeline, NoCageIsLooserThanTheModelsBox) {
  const Mesh cow = read_mesh(AUTOCAGE_ASSETS "/cow.off");
  for (int budget : {12, 30}) {
    PipelineOptions o;
    o.faces = budget;
    Pipeline p(cow, o);
    p.run();
    ASSERT_TRUE(p.state().check);
    EXPECT_TRUE(p.state().check->valid()) << p.state().check->reason;
    EXPECT_EQ(static_cast<int>(p.state().cage->F.size()), budget);
    const PipelineState *decimated = nullptr, *settled = nullptr;
    for (size_t i = 0; i < p.history_size(); ++i) {
      if (p.history(i).stage == Stage::Decimate) decimated = &p.history(i);
      if (p.history(i).stage == Stage::Settle) settled = &p.history(i);
    }
    ASSERT_NE(decimated, nullptr);
    ASSERT_NE(settled, nullptr);
    EXPECT_EQ(decimated->box_cage, budget == 12) << budget;
    const double box = decimated->bv.inflated(2 * clearance_of(o) * p.diagonal()).volume();
    EXPECT_LT(signed_volume(*decimated->cage), box * (1 + 1e-9)) << budget;
    // The flips and the settle only bring the cage in from there.
    EXPECT_LT(signed_volume(*settled->cage), box) << budget;
  }
}

TEST(Pipeline, TheStagesOfTheRunAreItsPath) {
  const Mesh bunny = read_mesh(AUTOCAGE_ASSETS "/bunny.obj");
  PipelineOptions paper = quick_options();
  EXPECT_EQ(names(stage_path(paper)),
            (std::vector<std::string>{"model", "bv", "tree", "hull", "net", "contract", "cage"}));
  PipelineOptions budget;
  budget.faces = 300;
  EXPECT_EQ(names(stage_path(budget)),
            (std::vector<std::string>{"model", "bv", "tree", "hull", "shell", "decimate", "flip",
                                      "settle", "cage"}));
  PipelineOptions hull = budget;
  hull.decimation = Decimation::Hull;
  EXPECT_EQ(names(stage_path(hull)),
            (std::vector<std::string>{"model", "bv", "tree", "hull", "shell", "net", "contract",
                                      "decimate", "flip", "settle", "cage"}));
  for (const PipelineOptions& o : {paper, budget, hull}) {
    Pipeline p(bunny, o);
    p.run();
    EXPECT_EQ(names(stages_made(p)), names(stage_path(o)));
    // The report lists them in that order, each with its time and what it made.
    const nlohmann::json report = pipeline_report(p);
    std::vector<std::string> listed;
    for (const auto& e : report["stages"]) {
      listed.push_back(e["name"]);
      EXPECT_GE(e["seconds"].get<double>(), 0.0);
      EXPECT_GT(e["faces"].get<int>(), 0) << e["name"];
      EXPECT_GT(e["vertices"].get<int>(), 0) << e["name"];
      EXPECT_FALSE(e["summary"].get<std::string>().empty());
    }
    EXPECT_EQ(listed, names(stage_path(o)));
    EXPECT_EQ(report["stages"].back()["faces"].get<size_t>(), p.state().cage->F.size());
    ASSERT_TRUE(p.state().check);
    EXPECT_TRUE(p.state().check->valid()) << p.state().check->reason;
    EXPECT_TRUE(report["check"]["valid"].get<bool>());
  }
}

// The decimation is a stage of batches: each takes faces away, and the cage at the end is the
// same whatever the batch size (one collapse a step included).
TEST(Pipeline, DecimationStepsByBatchesToTheSameCage) {
  const Mesh cow = read_mesh(AUTOCAGE_ASSETS "/cow.off");
  PipelineOptions o;
  o.faces = 300;
  Pipeline automatic(cow, o);
  automatic.run();
  int steps = 0, collapses = 0;
  size_t before = 0;
  for (size_t i = 1; i < automatic.history_size(); ++i) {
    const PipelineState& s = automatic.history(i);
    if (s.stage != Stage::Decimate) {
      before = s.cage ? s.cage->F.size() : s.shell ? s.shell->F.size() : 0;
      continue;
    }
    ++steps;
    collapses += automatic.report(i).collapses;
    EXPECT_EQ(s.cage->F.size(), before - 2 * automatic.report(i).collapses);
    EXPECT_LT(s.cage->F.size(), before);
    before = s.cage->F.size();
  }
  EXPECT_GE(steps, 10);
  EXPECT_LE(steps, 30);
  EXPECT_EQ(before, 300u);

  o.decimate_batch = 1;
  Pipeline one_at_a_time(cow, o);
  one_at_a_time.run();
  int single_steps = 0;
  for (size_t i = 1; i < one_at_a_time.history_size(); ++i) {
    if (one_at_a_time.report(i).stage != Stage::Decimate) continue;
    ++single_steps;
    EXPECT_EQ(one_at_a_time.report(i).collapses, 1);
  }
  EXPECT_EQ(single_steps, collapses);
  EXPECT_EQ(one_at_a_time.state().cage->V, automatic.state().cage->V);
  EXPECT_EQ(one_at_a_time.state().cage->F, automatic.state().cage->F);

  // A run nobody watches decimates in one step, to the same cage.
  o.decimate_batch.reset();
  o.watched = false;
  Pipeline unwatched(cow, o);
  unwatched.run();
  int unwatched_steps = 0;
  for (size_t i = 1; i < unwatched.history_size(); ++i) {
    if (unwatched.report(i).stage != Stage::Decimate) continue;
    ++unwatched_steps;
    EXPECT_EQ(unwatched.report(i).collapses, collapses);
  }
  EXPECT_EQ(unwatched_steps, 1);
  EXPECT_EQ(unwatched.state().cage->V, automatic.state().cage->V);
  EXPECT_EQ(unwatched.state().cage->F, automatic.state().cage->F);
}

// Going back into the decimation and forward again replays its states; changing an option of a
// later stage keeps them.
TEST(Pipeline, BackIntoTheDecimationAndOn) {
  PipelineOptions o;
  o.faces = 200;
  o.shell_faces = 600;
  Pipeline p(test::make_torus(1.0, 0.4, 32, 16), o);
  p.run_to(Stage::Decimate);
  const size_t first = p.cursor();
  const size_t faces = p.state().cage->F.size();
  p.step();
  ASSERT_EQ(p.state().stage, Stage::Decimate);
  EXPECT_LT(p.state().cage->F.size(), faces);
  p.back();
  EXPECT_EQ(p.cursor(), first);
  EXPECT_EQ(p.state().cage->F.size(), faces);
  p.run();
  const Mesh cage = *p.state().cage;
  PipelineOptions later = o;
  later.settle_iterations = 3;
  p.set_options(later);
  EXPECT_EQ(p.state().stage, Stage::Flip);
  p.run();
  EXPECT_TRUE(p.state().check->valid()) << p.state().check->reason;
  PipelineOptions again = later;
  again.settle_iterations = 6;
  p.set_options(again);
  p.run();
  EXPECT_EQ(p.state().cage->V, cage.V);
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

// The cow's cage at 300 faces spans the gap between two of its legs with two faces, 0.038 of the
// diagonal above it (the cage's Hausdorff distance). Rounds of lower_farthest split the faces
// that far, move their new vertices down and collapse elsewhere: 0.029, at the same face count.
TEST(Pipeline, LowerRoundsBringTheFarthestPointNearer) {
  const Mesh cow = read_mesh(AUTOCAGE_ASSETS "/cow.off");
  CageCheck checks[2];
  for (int rounds : {0, 2}) {
    PipelineOptions o;
    o.faces = 300;
    o.measure = true;
    o.lower_rounds = rounds;
    const std::vector<std::string> path = names(stage_path(o));
    EXPECT_EQ(std::count(path.begin(), path.end(), "lower"), rounds > 0 ? 1 : 0);
    Pipeline p(cow, o);
    p.run();
    ASSERT_TRUE(p.done());
    ASSERT_TRUE(p.state().check);
    const CageCheck& c = checks[rounds > 0] = *p.state().check;
    EXPECT_TRUE(c.valid()) << c.reason;
    EXPECT_EQ(c.faces, 300);
    if (rounds > 0) {
      const LowerStats& st = p.state().lower_stats;
      EXPECT_GE(st.rounds, 1);
      EXPECT_LT(st.after, st.before);
      // Its own figure (of the diagonal, as the check's) is the check's, to their tolerance.
      EXPECT_NEAR(st.after, c.hausdorff_cage_to_model, 2e-4);
    }
  }
  EXPECT_LT(checks[1].hausdorff_cage_to_model, 0.85 * checks[0].hausdorff_cage_to_model)
      << checks[1].hausdorff_cage_to_model << " against " << checks[0].hausdorff_cage_to_model;
  EXPECT_LT(checks[1].cage_volume, 1.01 * checks[0].cage_volume);
}

// Turning the rounds on after a run keeps the states up to the settle and makes the same cage as
// a run with them from the start; turning them off again gives back the cage without them.
TEST(Pipeline, LowerRoundsSetAfterARunStartFromTheSettledCage) {
  const Mesh cow = read_mesh(AUTOCAGE_ASSETS "/cow.off");
  PipelineOptions o;
  o.faces = 300;
  Pipeline p(cow, o);
  p.run();
  const Mesh plain = *p.state().cage;
  size_t settled = 0;
  for (size_t i = 0; i < p.history_size(); ++i) {
    if (p.history(i).stage <= Stage::Settle) settled = i + 1;
  }
  PipelineOptions lowered = o;
  lowered.lower_rounds = 2;
  p.set_options(lowered);
  EXPECT_EQ(p.history_size(), settled);
  p.run();
  Pipeline direct(cow, lowered);
  direct.run();
  EXPECT_EQ(p.state().cage->V, direct.state().cage->V);
  EXPECT_EQ(p.state().cage->F, direct.state().cage->F);
  EXPECT_NE(p.state().cage->V, plain.V);
  p.set_options(o);
  p.run();
  EXPECT_EQ(p.state().cage->V, plain.V);
  EXPECT_EQ(p.state().cage->F, plain.F);
}

// A round that brings the farthest point no nearer is not kept. The fandisk's cage at 300 faces
// is farthest at one of its vertices: no split lowers that point, and the cage comes back as the
// settle left it.
TEST(Pipeline, ALowerRoundThatDoesNotHelpIsNotKept) {
  const Mesh fandisk = read_mesh(AUTOCAGE_ASSETS "/fandisk.off");
  Mesh cages[2];
  for (int rounds : {0, 2}) {
    PipelineOptions o;
    o.faces = 300;
    o.lower_rounds = rounds;
    Pipeline p(fandisk, o);
    p.run();
    ASSERT_TRUE(p.done());
    cages[rounds > 0] = *p.state().cage;
    if (rounds > 0) {
      EXPECT_EQ(p.state().lower_stats.rounds, 0);
      EXPECT_EQ(p.state().lower_stats.before, p.state().lower_stats.after);
    }
  }
  EXPECT_EQ(cages[1].V, cages[0].V);
  EXPECT_EQ(cages[1].F, cages[0].F);
}

}  // namespace
}  // namespace autocage
