#include "core/decimate_to_model.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/check.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "core/model_pieces.h"
#include "core/options.h"
#include "core/pipeline.h"
#include "core/shell.h"
#include "test_meshes.h"

namespace autocage {
namespace {

Mesh concatenated(const std::vector<Mesh>& parts) {
  Mesh m;
  for (const Mesh& p : parts) {
    const int base = static_cast<int>(m.V.size());
    m.V.insert(m.V.end(), p.V.begin(), p.V.end());
    for (const Tri& t : p.F) m.F.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return m;
}

// The model's offset shell as the pipeline makes it for a face budget.
Mesh shell_of(const Mesh& model, const TriangleBvh& bvh, int faces) {
  PipelineOptions o;
  o.faces = faces;
  return offset_shell(bvh, bounding_box(model.V).diagonal(), shell_options(o));
}

CageCheck check_at_clearance(const Mesh& model, const Mesh& cage, double clearance) {
  CheckOptions c;
  c.clearance = 0.999 * clearance;  // relative; a hair less for rounding
  c.cage_samples = 2000;
  return check_cage(model, cage, c);
}

TEST(ModelPieces, JoinsCornersAtTheSamePlaceAndFindsPiecesThatFit) {
  // Two triangles of a soup meeting at a corner (own vertices, same position), and a third apart.
  Mesh soup;
  soup.V = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {2, 0, 0},
            {1, 1, 0}, {5, 5, 5}, {6, 5, 5}, {5, 6, 5}};
  soup.F = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
  const ModelPieces pieces(soup);
  EXPECT_EQ(pieces.count(), 2);
  int seen = 0;
  Aabb around_far;
  around_far.extend(Vec3(4, 4, 4));
  around_far.extend(Vec3(7, 7, 6));
  pieces.for_each_inside(around_far, [&](int v) {
    EXPECT_EQ(v, 6);
    ++seen;
    return true;
  });
  EXPECT_EQ(seen, 1);
  // A box that holds only part of a piece finds none.
  Aabb part;
  part.extend(Vec3(-1, -1, -1));
  part.extend(Vec3(1.5, 2, 1));
  seen = 0;
  pieces.for_each_inside(part, [&](int) { return ++seen, true; });
  EXPECT_EQ(seen, 0);
}

TEST(ModelPieces, NodesDecidedWholeGiveThePieceByPieceAnswer) {
  // A soup of 3000 small triangles, and a ball: visit says whether a piece's vertex lies outside
  // it, decide answers for a box wholly outside (1) or wholly inside (-1). Whatever a box holds,
  // the walk that decides nodes whole stops exactly when the piece-by-piece walk does, and
  // decides some nodes on the way.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1), d(-0.01, 0.01);
  Mesh soup;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const int base = static_cast<int>(soup.V.size());
    soup.V.push_back(p);
    soup.V.push_back(p + Vec3(d(rng), d(rng), d(rng)));
    soup.V.push_back(p + Vec3(d(rng), d(rng), d(rng)));
    soup.F.push_back({base, base + 1, base + 2});
  }
  const ModelPieces pieces(soup);
  ASSERT_EQ(pieces.count(), 3000);
  const Vec3 centre(0.5, 0.5, 0.5);
  int decided = 0;
  for (int i = 0; i < 200; ++i) {
    const double radius = 0.05 + 0.3 * u(rng);
    auto outside = [&](int vertex) { return (soup.V[vertex] - centre).norm() > radius; };
    auto decide = [&](const Aabb& b) {
      const double nearest = std::sqrt(point_box_distance_sq(centre, b));
      const double farthest = ((b.center() - centre).cwiseAbs() + 0.5 * b.extent()).norm();
      if (nearest > radius) return ++decided, 1;
      if (farthest < radius) return ++decided, -1;
      return 0;
    };
    Aabb box;
    box.extend(Vec3(u(rng), u(rng), u(rng)));
    box.extend(Vec3(u(rng), u(rng), u(rng)));
    EXPECT_EQ(pieces.for_each_inside(box, decide, outside), pieces.for_each_inside(box, outside))
        << i;
  }
  EXPECT_GT(decided, 0);
}

TEST(DecimateToModel, TheBunnysShellToExactlyTheBudget) {
  const Mesh bunny = test::read_asset("bunny.obj");
  const TriangleBvh bvh(bunny);
  const double diagonal = bounding_box(bunny.V).diagonal();
  const Mesh shell = shell_of(bunny, bvh, 300);
  ModelDecimateOptions o;
  o.faces = 300;
  ModelDecimateStats stats;
  const Mesh cage = decimate_to_model(shell, bvh, o, diagonal, &stats);
  EXPECT_EQ(cage.F.size(), 300u);
  const CageCheck c = check_at_clearance(bunny, cage, o.clearance);
  EXPECT_TRUE(c.valid()) << c.reason;
  EXPECT_GT(stats.collapses, 0);
  // It moves inward: tighter than the shell it started from, and than the progressive hull's
  // decimation of that shell.
  DecimateOptions h;
  h.faces = 300;
  const Mesh hull = decimate_cage(shell, h);
  EXPECT_LT(signed_volume(cage), signed_volume(shell));
  EXPECT_LT(signed_volume(cage), signed_volume(hull));
}

TEST(DecimateToModel, StepsInBatchesEndWhereTheDriverEnds) {
  const Mesh cow = test::read_asset("cow.off");
  const TriangleBvh bvh(cow);
  const double diagonal = bounding_box(cow.V).diagonal();
  const Mesh shell = shell_of(cow, bvh, 200);
  ModelDecimateOptions o;
  o.faces = 200;
  const Mesh whole = decimate_to_model(shell, bvh, o, diagonal);
  ModelDecimation d(shell, bvh, o, diagonal);
  int steps = 0, before = d.faces();
  while (!d.done()) {
    const int made = d.step(50);
    ASSERT_GT(made, 0);
    EXPECT_LE(made, 50);
    EXPECT_EQ(d.faces(), before - 2 * made);
    before = d.faces();
    ++steps;
  }
  EXPECT_GT(steps, 1);
  EXPECT_EQ(d.step(50), 0);
  const Mesh stepped = d.mesh();
  EXPECT_EQ(stepped.V, whole.V);
  EXPECT_EQ(stepped.F, whole.F);
  EXPECT_EQ(d.stats().collapses, (static_cast<int>(shell.F.size()) - 200) / 2);
}

TEST(DecimateToModel, ASmallPieceNearTheSurfaceStaysInside) {
  // A ball with a small separate ball just off its surface, inside the shell: collapses that
  // sink the cage toward the big ball must not pass over the small one, which the clearance
  // tests alone would allow (nothing of the cage comes near it).
  const Mesh big = test::make_uv_sphere(Vec3::Zero(), 1.0, 24);
  const Mesh small = test::make_uv_sphere(Vec3(0, 0, 1.06), 0.02, 6);
  const Mesh model = concatenated({big, small});
  const TriangleBvh bvh(model);
  const double diagonal = bounding_box(model.V).diagonal();
  const Mesh shell = shell_of(model, bvh, 100);
  ModelDecimateOptions o;
  o.faces = 100;
  ModelDecimateStats stats;
  const Mesh cage = decimate_to_model(shell, bvh, o, diagonal, &stats);
  EXPECT_EQ(cage.F.size(), 100u);
  const CageCheck c = check_at_clearance(model, cage, o.clearance);
  EXPECT_TRUE(c.valid()) << c.reason;
  EXPECT_EQ(c.vertices_outside, 0);
}

TEST(DecimateToModel, APartHiddenInsideDoesNotPullTheCageIn) {
  // A ball with a smaller one inside it, either way round (a hollow ball, or a part within a
  // part, as eyes within a head): the inner ball's triangles, nearest among the cage's vertices
  // to those above them, lend their planes to none, so the cage is about the one ball's (0.97
  // of its Hausdorff distance, the same volume; the inner planes, half a radius below the
  // surface, made it 2.2 times as far from the ball and 2 % larger).
  const Mesh ball = test::make_uv_sphere(Vec3::Zero(), 1.0, 24);
  Mesh inward = test::make_uv_sphere(Vec3::Zero(), 0.5, 16);
  for (Tri& t : inward.F) std::swap(t[1], t[2]);
  auto cage_of = [](const Mesh& model) {
    PipelineOptions o;
    o.faces = 300;
    o.decimation = Decimation::Model;
    o.measure = true;
    Pipeline p(model, o);
    p.run();
    EXPECT_TRUE(p.done());
    EXPECT_TRUE(p.state().check->valid()) << p.state().check->reason;
    EXPECT_EQ(p.state().check->faces, 300);
    return *p.state().check;
  };
  const CageCheck alone = cage_of(ball);
  for (const Mesh& inner : {inward, test::make_uv_sphere(Vec3::Zero(), 0.5, 16)}) {
    const CageCheck nested = cage_of(concatenated({ball, inner}));
    EXPECT_LT(nested.hausdorff_cage_to_model, 1.25 * alone.hausdorff_cage_to_model);
    EXPECT_LT(nested.cage_volume, 1.01 * alone.cage_volume);
  }
}

TEST(DecimateToModel, ManySeparatePiecesStillGetTheBudget) {
  PipelineOptions o;
  o.faces = 300;
  o.decimation = Decimation::Model;
  Pipeline p(test::make_ball_lattice(3, 3.0), o);
  p.run();
  ASSERT_TRUE(p.done());
  const CageCheck c = check_cage(p.model(), *p.state().cage);
  EXPECT_TRUE(c.valid()) << c.reason;
  EXPECT_EQ(c.faces, 300);
}

TEST(DecimateToModel, TheSettledCageKeepsItsAngles) {
  // The decimation and the flips create no angle below 3 degrees, and the settle after them
  // makes none: a move that would is refused, and so are two neighbours' moves that would
  // together (at 1000 faces the cow's cage had a 2.1-degree angle before they were).
  const Mesh cow = test::read_asset("cow.off");
  for (int faces : {300, 1000}) {
    PipelineOptions o;
    o.faces = faces;
    o.decimation = Decimation::Model;
    Pipeline p(cow, o);
    p.run();
    const CageCheck c = check_cage(p.model(), *p.state().cage);
    EXPECT_TRUE(c.valid()) << c.reason;
    EXPECT_GE(c.min_angle_deg, o.min_angle_deg - 1e-9) << faces;
    EXPECT_LT(c.max_aspect_ratio, 25.0) << faces;
  }
}

TEST(DecimateToModel, TheOptionSelectsThePathAndDropsTheNet) {
  PipelineOptions a;
  a.faces = 300;
  EXPECT_TRUE(decimates_the_shell(a));  // auto is model
  a.decimation = Decimation::Hull;
  PipelineOptions b = a;
  set_option(b, "decimation", "model");
  EXPECT_EQ(b.decimation, Decimation::Model);
  EXPECT_EQ(get_option(b, "decimation"), "model");
  EXPECT_THROW(set_option(b, "decimation", "qslim"), OptionError);
  // The shell itself is decimated: no net between, no contraction.
  EXPECT_TRUE(decimates_the_shell(b));
  EXPECT_FALSE(decimates_the_shell(a));
  const std::vector<Stage> path = stage_path(b);
  EXPECT_EQ(std::find(path.begin(), path.end(), Stage::Net), path.end());
  EXPECT_EQ(std::find(path.begin(), path.end(), Stage::Contract), path.end());
  EXPECT_EQ(stage_names(path), "model, bv, tree, hull, shell, decimate, flip, settle, cage");
  EXPECT_EQ(first_stage_changed(a, b), Stage::Net);
  Pipeline p(test::read_asset("hand.off"), b);
  p.run();
  std::vector<Stage> made;
  for (size_t i = 0; i < p.history_size(); ++i) {
    if (made.empty() || made.back() != p.report(i).stage) made.push_back(p.report(i).stage);
  }
  EXPECT_EQ(made, path);
}

TEST(DecimateToModel, ThePipelinesCagesOfTheAssetsAreValidAtTheBudget) {
  for (const char* name : {"knot.off", "mushroom.off", "hand.off"}) {
    PipelineOptions o;
    o.faces = 100;
    o.decimation = Decimation::Model;
    Pipeline p(test::read_asset(name), o);
    p.run();
    ASSERT_TRUE(p.done()) << name;
    const CageCheck c = check_cage(p.model(), *p.state().cage);
    EXPECT_TRUE(c.valid()) << name << ": " << c.reason;
    EXPECT_EQ(c.faces, 100) << name;
  }
}

TEST(DecimateToModel, EveryBatchLeavesAValidCageWhileTheHalvesWork) {
  // Shells of thousands of faces are decimated in two halves at once, apart by a band; the settle
  // before the collapses moves vertices out of the band or across it. Every cage on the way, the
  // halves' joined and the whole's after them, is valid and keeps the clearance.
  const Mat3 turn = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (const Mesh& model : {test::make_torus_knot(2, 3, 0.4, 256, 24),
                            test::transformed(test::make_ball_lattice(2, 3.0), turn)}) {
    ASSERT_GT(signed_volume(model), 0);
    const TriangleBvh bvh(model);
    const double diagonal = bounding_box(model.V).diagonal();
    const Mesh shell = shell_of(model, bvh, 1000);
    ASSERT_GE(shell.F.size(), 2000u);  // decimated in halves
    ModelDecimateOptions o;
    o.faces = 1000;
    ModelDecimation d(shell, bvh, o, diagonal);
    while (d.step(200) > 0) {
      const CageCheck c = check_at_clearance(model, d.mesh(), o.clearance);
      ASSERT_TRUE(c.valid()) << d.faces() << " faces: " << c.reason;
    }
    EXPECT_EQ(d.faces(), 1000);
  }
}

TEST(DecimateToModel, ThePipelinesCagesOfAThousandFacesAreValid) {
  for (const char* name : {"knot.off", "hand.off", "fandisk.off"}) {
    PipelineOptions o;
    o.faces = 1000;
    o.decimation = Decimation::Model;
    Pipeline p(test::read_asset(name), o);
    p.run();
    ASSERT_TRUE(p.done()) << name;
    const CageCheck c = check_cage(p.model(), *p.state().cage);
    EXPECT_TRUE(c.valid()) << name << ": " << c.reason;
    EXPECT_EQ(c.faces, 1000) << name;
  }
}

}  // namespace
}  // namespace autocage
