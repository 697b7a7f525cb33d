#include "core/shell.h"

#include <gtest/gtest.h>

#include <random>

#include "core/check.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "test_meshes.h"

namespace autocage {
namespace {

// The shell is a valid cage at the offset: check_cage with that clearance covers closed,
// manifold, outward, no self-intersection, no contact within the offset, and the model inside.
void expect_valid_shell(const Mesh& model, const ShellOptions& options, ShellStats* out = nullptr) {
  const TriangleBvh bvh(model);
  const double diagonal = bounding_box(model.V).diagonal();
  ShellStats stats;
  const Mesh shell = offset_shell(bvh, diagonal, options, &stats);
  ASSERT_FALSE(shell.empty());
  CheckOptions co;
  co.clearance = 0.999 * options.offset;
  const CageCheck check = check_cage(model, shell, co);
  EXPECT_TRUE(check.valid()) << check.reason;
  // Every shell vertex is a corner of an outside cell, so at least the offset away; and of a
  // solid cell near the model (or filled next to one), so not much more.
  for (const Vec3& v : shell.V) {
    const double d = std::sqrt(bvh.closest_point(v).distance_sq) / diagonal;
    EXPECT_GE(d, 0.999 * options.offset);
    EXPECT_LE(d, options.offset + 3 * std::sqrt(3.0) * options.cell.value_or(kShellCell) + 1e-9);
  }
  if (out) *out = stats;
}

TEST(Shell, ValidAroundEveryAsset) {
  for (const std::string& name : test::asset_names()) {
    SCOPED_TRACE(name);
    expect_valid_shell(test::read_asset(name), {1.0 / 48, 0.01});
  }
}

TEST(Shell, TighterThanTheHullOnAConcaveModel) {
  const Mesh model = test::read_asset("cow.off");
  const TriangleBvh bvh(model);
  const double diagonal = bounding_box(model.V).diagonal();
  const Mesh shell = offset_shell(bvh, diagonal, {1.0 / 64, 0.01});
  const double model_volume = signed_volume(model);
  // The cow is well under half its hull; a shell 1-4 % of the diagonal away stays near it.
  EXPECT_GT(signed_volume(shell), model_volume);
  EXPECT_LT(signed_volume(shell), 2.2 * model_volume);
}

TEST(Shell, FillsTheInsideOfAnOpenModel) {
  // A box without its top face: the flood cannot get in through a gap narrower than the offset,
  // and through a wider one it wraps the walls; either way the cage is valid.
  Mesh box = test::make_box(Vec3::Zero(), Vec3::Ones());
  Mesh open = box;
  open.F.clear();
  for (size_t f = 0; f < box.F.size(); ++f) {
    if (face_normal(box, static_cast<int>(f)).z() < 0.5) open.F.push_back(box.F[f]);
  }
  ASSERT_EQ(open.F.size(), 10u);
  expect_valid_shell(open, {1.0 / 40, 0.01});
  expect_valid_shell(open, {1.0 / 40, 0.3});
}

TEST(Shell, WrapsOverlappingAndSeparatePieces) {
  Mesh soup = test::make_box(Vec3::Zero(), Vec3::Ones());
  const Mesh second = test::make_box(Vec3(0.5, 0.5, 0.5), Vec3(1.5, 1.2, 1.7));
  const Mesh far = test::make_uv_sphere(Vec3(5, 0, 0), 0.5, 8);
  for (const Mesh* m : {&second, &far}) {
    const int base = static_cast<int>(soup.V.size());
    soup.V.insert(soup.V.end(), m->V.begin(), m->V.end());
    for (Tri t : m->F) soup.F.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  expect_valid_shell(soup, {1.0 / 64, 0.01});
}

// Two boxes 0.2 apart, the offset 0.026 and the cell 0.065: a column of cells between them lies
// more than the offset from both, though the cells' centres are nearer to them than the offset
// plus half a cell's diagonal (0.083), so a test of the centres alone would join the boxes.
TEST(Shell, KeepsOpenAGapWhereNoPointOfACellIsWithinTheOffset) {
  Mesh two = test::make_box(Vec3::Zero(), Vec3::Ones());
  const Mesh second = test::make_box(Vec3(1.2, 0, 0), Vec3(2.2, 1, 1));
  const int base = static_cast<int>(two.V.size());
  two.V.insert(two.V.end(), second.V.begin(), second.V.end());
  for (Tri t : second.F) two.F.push_back({t[0] + base, t[1] + base, t[2] + base});
  ShellStats stats;
  expect_valid_shell(two, {1.0 / 40, 0.01}, &stats);
  EXPECT_EQ(stats.components, 2);
}

TEST(Shell, ScatteredSpecksNeedFillingToStayManifold) {
  // Tiny triangles at random: the near cells touch along edges and at corners only, which a
  // plain voxel boundary turns into non-manifold edges and vertices.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  Mesh specks;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const int b = static_cast<int>(specks.V.size());
    specks.V.push_back(p);
    specks.V.push_back(p + Vec3(1e-3, 0, 0));
    specks.V.push_back(p + Vec3(0, 1e-3, 0));
    specks.F.push_back({b, b + 1, b + 2});
  }
  ShellStats stats;
  expect_valid_shell(specks, {1.0 / 40, 0.001}, &stats);
  EXPECT_GT(stats.filled_cells, 0);
}

TEST(Shell, JoinsManyPiecesAndFillsTheirHolesWhenAskedTo) {
  // 27 balls on a 3x3x3 lattice, a radius apart: 27 pieces. Asked for at most 4 pieces and
  // handles, the closing joins the balls; joined only where they are nearest, the lattice would
  // have tunnels (28 handles), which the next closing fills.
  const Mesh balls = test::make_ball_lattice(3, 3.0);
  const TriangleBvh bvh(balls);
  const double diagonal = bounding_box(balls.V).diagonal();
  ShellStats apart;
  offset_shell(bvh, diagonal, {1.0 / 48, 0.0075}, &apart);
  EXPECT_EQ(apart.components, 27);
  EXPECT_EQ(apart.genus, 0);
  EXPECT_EQ(apart.closing, 0);

  ShellStats joined;
  const Mesh shell = offset_shell(bvh, diagonal, {1.0 / 48, 0.0075, 4}, &joined);
  EXPECT_GT(joined.closing, 0);
  EXPECT_LE(joined.components + joined.genus, 4);
  // The counts are the mesh's: V - E + F = 2 (pieces - handles), E = 3F / 2.
  EXPECT_EQ(static_cast<long>(shell.V.size()) - static_cast<long>(shell.F.size()) / 2,
            2L * (joined.components - joined.genus));
  CheckOptions co;
  co.clearance = 0.999 * 0.0075;
  const CageCheck check = check_cage(balls, shell, co);
  EXPECT_TRUE(check.valid()) << check.reason;
  for (const Vec3& v : shell.V) {
    EXPECT_GE(std::sqrt(bvh.closest_point(v).distance_sq) / diagonal, 0.999 * 0.0075);
  }
}

TEST(Shell, AFlatModelGetsASolidShell) {
  Mesh tri;
  tri.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  tri.F = {{0, 1, 2}};
  expect_valid_shell(tri, {1.0 / 32, 0.01});
}

TEST(Shell, RefusesBadOptions) {
  const Mesh model = test::make_box(Vec3::Zero(), Vec3::Ones());
  const TriangleBvh bvh(model);
  EXPECT_THROW(offset_shell(bvh, std::sqrt(3.0), {0, 0.01}), OptionError);
  EXPECT_THROW(offset_shell(bvh, std::sqrt(3.0), {0.01, -1}), OptionError);
  EXPECT_THROW(offset_shell(bvh, std::sqrt(3.0), {1e-3, 0.01}), OptionError);  // 1G cells
}

}  // namespace
}  // namespace autocage
