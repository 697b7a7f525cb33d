// Mean value and Green coordinates: partition of unity, reproduction of the identity and of affine
// maps (mean value) or similarities (Green), robustness near the cage, and the binary weights file.
#include "core/coordinates.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "core/errors.h"
#include "core/mesh_io.h"
#include "test_meshes.h"

namespace autocage {
namespace {

// ---- cages built in code (closed, CCW seen from outside) ----

Mesh box_cage(const Vec3& lo, const Vec3& hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    m.V.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  }
  // Each quad (a, b, c, d) is CCW seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.F.push_back({q[0], q[1], q[2]});
    m.F.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// A non-convex star: the level-1 icosphere with its original 12 vertices pushed out to radius 2.
Mesh spiky_cage() {
  Mesh m = make_icosphere(1);
  for (int i = 0; i < 12; ++i) m.V[i] *= 2.0;
  return m;
}

Aabb box_of(const Mesh& m) { return bounding_box(m.V); }

// Winding number by solid angles (Van Oosterom and Strackee), to pick points inside a cage.
double winding_number(const Mesh& cage, const Vec3& x) {
  double total = 0;
  for (const Tri& t : cage.F) {
    Vec3 a = cage.V[t[0]] - x, b = cage.V[t[1]] - x, c = cage.V[t[2]] - x;
    double la = a.norm(), lb = b.norm(), lc = c.norm();
    double det = a.dot(b.cross(c));
    double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(det, den);
  }
  return total / (4.0 * M_PI);
}

// Random points strictly inside the cage, at least `margin` (relative to the bbox) from its box.
std::vector<Vec3> random_points_inside(const Mesh& cage, int count, unsigned seed) {
  std::mt19937 rng(seed);
  const Aabb box = box_of(cage);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> pts;
  while (static_cast<int>(pts.size()) < count) {
    Vec3 p = box.min + Vec3(unit(rng), unit(rng), unit(rng)).cwiseProduct(box.extent());
    if (winding_number(cage, p) > 0.5) pts.push_back(p);
  }
  return pts;
}

// Points at decreasing distances inside each of a few faces, near edges and near vertices.
std::vector<Vec3> points_near_surface(const Mesh& cage) {
  std::vector<Vec3> pts;
  const double diag = box_of(cage).diagonal();
  const double dists[] = {1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14, 0.0};
  for (size_t f = 0; f < cage.F.size(); f += std::max<size_t>(1, cage.F.size() / 6)) {
    const Tri& t = cage.F[f];
    const Vec3 a = cage.V[t[0]], b = cage.V[t[1]], c = cage.V[t[2]];
    const Vec3 n = face_normal(cage, static_cast<int>(f));
    const Vec3 spots[] = {(a + b + c) / 3.0,                    // face centre
                          0.5 * (a + b) + 1e-3 * (c - a),       // near an edge
                          a + 1e-3 * (b - a) + 1e-3 * (c - a),  // near a corner
                          0.5 * (b + c)};                       // on an edge
    for (const Vec3& s : spots) {
      for (double d : dists) {
        // Near a sharp corner or a reflex edge, a step along -n can leave the cage.
        const Vec3 p = s - d * diag * n;
        if (d == 0 || winding_number(cage, p) > 0.5) pts.push_back(p);
      }
    }
  }
  for (const Vec3& v : cage.V) {
    const Vec3 inward = (box_of(cage).center() - v).normalized();
    for (double d : dists) {
      const Vec3 p = v + d * diag * inward;
      if (d == 0 || winding_number(cage, p) > 0.5) pts.push_back(p);
    }
  }
  return pts;
}

double max_error(const std::vector<Vec3>& got, const std::vector<Vec3>& want) {
  EXPECT_EQ(got.size(), want.size());
  double e = 0;
  for (size_t i = 0; i < got.size() && i < want.size(); ++i) {
    EXPECT_TRUE(got[i].allFinite()) << "point " << i;
    e = std::max(e, (got[i] - want[i]).norm());
  }
  return e;
}

Mesh transformed(const Mesh& m, const Mat3& a, const Vec3& b) {
  Mesh out = m;
  for (Vec3& v : out.V) v = a * v + b;
  return out;
}

std::vector<Vec3> transformed(const std::vector<Vec3>& pts, const Mat3& a, const Vec3& b) {
  std::vector<Vec3> out;
  for (const Vec3& p : pts) out.push_back(a * p + b);
  return out;
}

Mat3 some_affine() {
  Mat3 a;
  a << 1.3, 0.4, -0.2, -0.1, 0.7, 0.5, 0.3, -0.6, 1.8;
  return a;
}

Mat3 some_similarity() {
  return 1.7 * Eigen::AngleAxisd(0.9, Vec3(1, 2, -0.5).normalized()).toRotationMatrix();
}

struct NamedCage {
  const char* name;
  Mesh cage;
};

std::vector<NamedCage> test_cages() {
  return {{"box", box_cage(Vec3(-1, -0.5, -2), Vec3(2, 1.5, 1))},
          {"octahedron", test::make_octahedron_sphere(0)},
          {"icosphere2", make_icosphere(2)},
          {"spiky (non-convex)", spiky_cage()},
          {"L-shape (non-convex)", test::make_l_shape()}};
}

// Tolerances relative to the cage's bbox diagonal.
constexpr double kInteriorTol = 1e-10;
constexpr double kSurfaceTol = 1e-8;

// ---- mean value coordinates ----

TEST(MeanValueCoordinates, PartitionOfUnityAndPositiveInConvexCages) {
  for (const auto& [name, cage] : test_cages()) {
    SCOPED_TRACE(name);
    const auto pts = random_points_inside(cage, 300, 1);
    const CageBinding b = bind_to_cage(pts, cage, CoordinateType::MeanValue);
    ASSERT_EQ(b.num_points(), 300);
    ASSERT_EQ(b.weights.cols(), static_cast<long>(cage.V.size()));
    EXPECT_EQ(b.face_weights().cols(), 0);
    const bool convex = std::string(name).find("non-convex") == std::string::npos;
    double min_weight = 1;
    for (int p = 0; p < b.num_points(); ++p) {
      EXPECT_NEAR(b.weights.row(p).sum(), 1.0, 1e-12);
      min_weight = std::min(min_weight, b.weights.row(p).minCoeff());
    }
    // 3D mean value coordinates are positive inside convex cages (Floater, Kos, Reimers 2005).
    if (convex) {
      EXPECT_GT(min_weight, 0.0);
    }
  }
}

TEST(MeanValueCoordinates, ReproduceIdentityAndAffineMaps) {
  for (const auto& [name, cage] : test_cages()) {
    SCOPED_TRACE(name);
    const double diag = box_of(cage).diagonal();
    const auto pts = random_points_inside(cage, 300, 2);
    const CageBinding b = bind_to_cage(pts, cage, CoordinateType::MeanValue);
    EXPECT_LT(max_error(deform(b, cage), pts), kInteriorTol * diag);
    const Mat3 a = some_affine();
    const Vec3 t(0.5, -3, 7);
    const double moved_diag = box_of(transformed(cage, a, t)).diagonal();
    EXPECT_LT(max_error(deform(b, transformed(cage, a, t)), transformed(pts, a, t)),
              kInteriorTol * moved_diag);
  }
}

TEST(MeanValueCoordinates, NonConvexCageHasNegativeWeightsButStillReproduces) {
  const Mesh cage = spiky_cage();
  const auto pts = random_points_inside(cage, 500, 3);
  const CageBinding b = bind_to_cage(pts, cage, CoordinateType::MeanValue);
  // Points in the spikes see some cage vertices from behind: some weights are negative.
  EXPECT_LT(b.weights.minCoeff(), 0.0);
  EXPECT_LT(max_error(deform(b, cage), pts), kInteriorTol * box_of(cage).diagonal());
}

TEST(MeanValueCoordinates, PointsOnOrNearTheCageAreFiniteAndReproduced) {
  for (const auto& [name, cage] : test_cages()) {
    SCOPED_TRACE(name);
    const double diag = box_of(cage).diagonal();
    const auto pts = points_near_surface(cage);
    const CageBinding b = bind_to_cage(pts, cage, CoordinateType::MeanValue);
    ASSERT_TRUE(b.weights.allFinite());
    for (int p = 0; p < b.num_points(); ++p) {
      EXPECT_NEAR(b.weights.row(p).sum(), 1.0, 1e-9) << "point " << p;
    }
    EXPECT_LT(max_error(deform(b, cage), pts), kSurfaceTol * diag);
    const Mat3 a = some_affine();
    const Vec3 t(1, 2, 3);
    EXPECT_LT(max_error(deform(b, transformed(cage, a, t)), transformed(pts, a, t)),
              kSurfaceTol * box_of(transformed(cage, a, t)).diagonal());
  }
}

TEST(MeanValueCoordinates, PointAtACageVertexTakesThatVertex) {
  const Mesh cage = test::make_octahedron_sphere(0);
  const CageBinding b = bind_to_cage({cage.V[2]}, cage, CoordinateType::MeanValue);
  EXPECT_EQ(b.weights(0, 2), 1.0);
  EXPECT_EQ(b.weights.row(0).cwiseAbs().sum(), 1.0);
}

// ---- Green coordinates ----

TEST(GreenCoordinates, PhiSumsToOneInside) {
  for (const auto& [name, cage] : test_cages()) {
    SCOPED_TRACE(name);
    const auto pts = random_points_inside(cage, 300, 4);
    const CageBinding b = bind_to_cage(pts, cage, CoordinateType::Green);
    ASSERT_EQ(b.weights.cols(), static_cast<long>(cage.V.size() + cage.F.size()));
    ASSERT_EQ(b.face_weights().cols(), static_cast<long>(cage.F.size()));
    for (int p = 0; p < b.num_points(); ++p) {
      // sum phi is the winding number; psi is a positive single-layer potential.
      EXPECT_NEAR(b.vertex_weights().row(p).sum(), 1.0, 1e-12);
      EXPECT_GT(b.face_weights().row(p).minCoeff(), 0.0);
    }
  }
}

TEST(GreenCoordinates, ReproduceIdentityAndSimilarities) {
  for (const auto& [name, cage] : test_cages()) {
    SCOPED_TRACE(name);
    const double diag = box_of(cage).diagonal();
    const auto pts = random_points_inside(cage, 300, 5);
    const CageBinding b = bind_to_cage(pts, cage, CoordinateType::Green);
    EXPECT_LT(max_error(deform(b, cage), pts), kInteriorTol * diag);
    const Mat3 s = some_similarity();
    const Vec3 t(-4, 0.25, 9);
    EXPECT_LT(max_error(deform(b, transformed(cage, s, t)), transformed(pts, s, t)),
              kInteriorTol * 1.7 * diag);
  }
}

TEST(GreenCoordinates, DoNotReproduceAGeneralAffineMap) {
  // Green coordinates trade affine invariance for shape preservation: a shear of the cage does
  // not shear the interior exactly. This guards against degenerate coordinates that would.
  const Mesh cage = make_icosphere(1);
  const auto pts = random_points_inside(cage, 100, 6);
  const CageBinding b = bind_to_cage(pts, cage, CoordinateType::Green);
  const Mat3 a = some_affine();
  EXPECT_GT(
      max_error(deform(b, transformed(cage, a, Vec3::Zero())), transformed(pts, a, Vec3::Zero())),
      1e-3);
}

TEST(GreenCoordinates, StretchFactorIsTheUniformScale) {
  const Mesh cage = make_icosphere(1);
  for (double s :
       green_stretch_factors(cage, transformed(cage, some_similarity(), Vec3(1, 1, 1)).V)) {
    EXPECT_NEAR(s, 1.7, 1e-12);
  }
}

TEST(GreenCoordinates, PointsOnOrNearTheCageAreFiniteAndReproduced) {
  for (const auto& [name, cage] : test_cages()) {
    SCOPED_TRACE(name);
    const double diag = box_of(cage).diagonal();
    const auto pts = points_near_surface(cage);
    const CageBinding b = bind_to_cage(pts, cage, CoordinateType::Green);
    ASSERT_TRUE(b.weights.allFinite());
    EXPECT_LT(max_error(deform(b, cage), pts), kSurfaceTol * diag);
    const Mat3 s = some_similarity();
    const Vec3 t(1, 2, 3);
    EXPECT_LT(max_error(deform(b, transformed(cage, s, t)), transformed(pts, s, t)),
              kSurfaceTol * 1.7 * diag);
  }
}

// ---- both ----

TEST(CageBinding, WeightsDoNotDependOnTheThreadCount) {
  const Mesh cage = make_icosphere(2);
  const auto pts = random_points_inside(cage, 2000, 7);
  for (CoordinateType type : {CoordinateType::MeanValue, CoordinateType::Green}) {
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const CageBinding one = bind_to_cage(pts, cage, type);
    const auto moved_one = deform(one, transformed(cage, some_affine(), Vec3(1, 0, 0)));
    omp_set_num_threads(3);
    const CageBinding three = bind_to_cage(pts, cage, type);
    const auto moved_three = deform(three, transformed(cage, some_affine(), Vec3(1, 0, 0)));
    omp_set_num_threads(threads);
    EXPECT_TRUE(one.weights == three.weights);
    EXPECT_TRUE(moved_one == moved_three);
  }
}

TEST(CageBinding, DeformRejectsACageWithOtherVerticesOrFaces) {
  const Mesh cage = test::make_octahedron_sphere(0);
  const CageBinding b = bind_to_cage({Vec3(0.1, 0.2, 0.1)}, cage, CoordinateType::Green);
  Mesh more = cage;
  more.V.push_back(Vec3(5, 5, 5));
  EXPECT_THROW(deform(b, more), OptionError);
  std::vector<Vec3> out;
  EXPECT_THROW(deform_into(b, more.V, out), OptionError);
  Mesh other = cage;
  std::swap(other.F[0], other.F[1]);
  EXPECT_THROW(deform(b, other), OptionError);
}

TEST(CageBinding, RejectsOpenNonManifoldAndDegenerateCages) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 0)};
  Mesh open = test::make_octahedron_sphere(0);
  open.F.pop_back();
  EXPECT_THROW(bind_to_cage(pts, open, CoordinateType::MeanValue), InputError);
  Mesh flipped = test::make_octahedron_sphere(0);
  std::swap(flipped.F[0][1], flipped.F[0][2]);
  EXPECT_THROW(bind_to_cage(pts, flipped, CoordinateType::Green), InputError);
  Mesh bad_index = test::make_octahedron_sphere(0);
  bad_index.F[3][1] = 17;
  EXPECT_THROW(bind_to_cage(pts, bad_index, CoordinateType::MeanValue), InputError);
  Mesh degenerate = test::make_octahedron_sphere(0);
  degenerate.V[4] = Vec3(0, 0, 0);  // the upper four faces become flat... and stay closed
  degenerate.V[0] = Vec3(0, 0, 0);
  EXPECT_THROW(bind_to_cage(pts, degenerate, CoordinateType::Green), InputError);
  EXPECT_THROW(bind_to_cage(pts, Mesh{}, CoordinateType::Green), InputError);
  EXPECT_THROW(
      bind_to_cage({Vec3(NAN, 0, 0)}, test::make_octahedron_sphere(0), CoordinateType::Green),
      OptionError);
}

TEST(CageBinding, DeformIntoReusesTheOutputAndMatchesDeform) {
  const Mesh cage = make_icosphere(1);
  const auto pts = random_points_inside(cage, 200, 8);
  const CageBinding b = bind_to_cage(pts, cage, CoordinateType::Green);
  std::vector<Vec3> out(pts.size());
  const Vec3* data = out.data();
  for (int frame = 0; frame < 3; ++frame) {
    const Mesh moved = transformed(cage, (1.0 + 0.1 * frame) * Mat3::Identity(), Vec3(frame, 0, 0));
    deform_into(b, moved.V, out);
    EXPECT_EQ(out.data(), data);
    EXPECT_TRUE(out == deform(b, moved));
  }
}

TEST(CageBinding, EmptyPointSetGivesEmptyResult) {
  const CageBinding b =
      bind_to_cage({}, test::make_octahedron_sphere(0), CoordinateType::MeanValue);
  EXPECT_EQ(b.num_points(), 0);
  EXPECT_TRUE(deform(b, test::make_octahedron_sphere(0)).empty());
}

// ---- binding file ----

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/autocage_coordinates_test_" + name;
}

std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TEST(BindingFile, RoundTripsBothTypes) {
  const Mesh cage = spiky_cage();
  const auto pts = random_points_inside(cage, 50, 9);
  for (CoordinateType type : {CoordinateType::MeanValue, CoordinateType::Green}) {
    const CageBinding b = bind_to_cage(pts, cage, type);
    const std::string path = temp_path(coordinate_type_name(type));
    save_binding(path, b);
    const CageBinding c = load_binding(path);
    EXPECT_EQ(c.type, type);
    EXPECT_TRUE(c.cage.V == cage.V);
    EXPECT_TRUE(c.cage.F == cage.F);
    EXPECT_TRUE(c.weights == b.weights);
    std::remove(path.c_str());
  }
}

TEST(BindingFile, RejectsTruncatedCorruptAndForeignFiles) {
  const Mesh cage = test::make_octahedron_sphere(0);
  const CageBinding b =
      bind_to_cage(random_points_inside(cage, 20, 10), cage, CoordinateType::Green);
  const std::string path = temp_path("bad");
  save_binding(path, b);
  const std::string good = read_bytes(path);

  auto expect_rejected = [&](const std::string& bytes, const char* what) {
    write_bytes(path, bytes);
    try {
      load_binding(path);
      ADD_FAILURE() << what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  expect_rejected(good.substr(0, good.size() - 1), "truncated weights");
  expect_rejected(good.substr(0, 20), "truncated header");
  expect_rejected(good + "x", "trailing byte");
  expect_rejected("", "empty file");
  expect_rejected("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "a mesh file");
  std::string version = good;
  version[8] = 7;  // format version 7
  expect_rejected(version, "future version");
  std::string cols = good;
  cols[16 + 24] = 99;  // the column count
  expect_rejected(cols, "inconsistent sizes");
  std::string index = good;
  const size_t faces_at = 48 + b.cage.V.size() * 24;
  index[faces_at] = 100;  // a face index out of range
  expect_rejected(index, "bad face index");
  std::remove(path.c_str());
  EXPECT_THROW(load_binding(temp_path("missing")), IoError);
}

// ---- a real model ----

// A level-2 icosphere around the model's bbox, with room to spare: every vertex is inside.
Mesh enclosing_cage(const std::vector<Vec3>& points) {
  const Aabb box = bounding_box(points);
  Mesh cage = make_icosphere(2);
  for (Vec3& v : cage.V) v = box.center() + 0.6 * box.diagonal() * v;
  return cage;
}

TEST(CageDeformation, BunnyKeepsItsVerticesThroughIdentityAndReproducedMaps) {
  const Mesh bunny = read_mesh(std::string(AUTOCAGE_ASSETS) + "/bunny.obj");
  const Mesh cage = enclosing_cage(bunny.V);
  const double diag = bounding_box(bunny.V).diagonal();
  for (CoordinateType type : {CoordinateType::MeanValue, CoordinateType::Green}) {
    SCOPED_TRACE(coordinate_type_name(type));
    const CageBinding b = bind_to_cage(bunny.V, cage, type);
    ASSERT_EQ(b.num_points(), static_cast<int>(bunny.V.size()));
    const auto same = deform(b, cage);
    ASSERT_EQ(same.size(), bunny.V.size());
    EXPECT_LT(max_error(same, bunny.V), 1e-9 * diag);
    const Mat3 a = type == CoordinateType::MeanValue ? some_affine() : some_similarity();
    const Vec3 t(0.3, -0.2, 0.1);
    EXPECT_LT(max_error(deform(b, transformed(cage, a, t)), transformed(bunny.V, a, t)),
              1e-9 * diag * 2);
    // A non-affine pull on one cage vertex moves the bunny smoothly: nearest vertices most.
    Mesh pulled = cage;
    pulled.V[0] += 0.2 * diag * (cage.V[0] - bounding_box(cage.V).center()).normalized();
    const auto moved = deform(b, pulled);
    double nearest = 1e30, farthest = 0, move_near = 0, move_far = 0;
    for (size_t i = 0; i < moved.size(); ++i) {
      ASSERT_TRUE(moved[i].allFinite());
      const double dist = (bunny.V[i] - cage.V[0]).norm();
      const double move = (moved[i] - bunny.V[i]).norm();
      if (dist < nearest) nearest = dist, move_near = move;
      if (dist > farthest) farthest = dist, move_far = move;
    }
    EXPECT_GT(move_near, move_far);
  }
}

}  // namespace
}  // namespace autocage
