// Cage deformation: binding 50k points to a 320-face cage (level-2 icosphere) and deforming them,
// with mean value and Green coordinates. Targets on a 2-core machine: bind <= 1 s, deform <= 10 ms.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "core/coordinates.h"

namespace {

using namespace autocage;

// Icosahedron subdivided twice, on the unit sphere: 162 vertices, 320 faces.
Mesh icosphere_cage() {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  m.V = {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0),
         Vec3(0, -1, t), Vec3(0, 1, t), Vec3(0, -1, -t), Vec3(0, 1, -t),
         Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)};
  m.F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
         {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
         {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3& v : m.V) v.normalize();
  for (int i = 0; i < 2; ++i) {
    m = subdivide_midpoint(m);
    for (Vec3& v : m.V) v.normalize();
  }
  return m;
}

// Uniform random points in the ball of radius 0.9 (inside the cage, which has inradius > 0.95).
std::vector<Vec3> points_in_ball(int count) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Vec3> pts;
  pts.reserve(count);
  while (static_cast<int>(pts.size()) < count) {
    Vec3 p(unit(rng), unit(rng), unit(rng));
    if (p.squaredNorm() < 1.0) pts.push_back(0.9 * p);
  }
  return pts;
}

// A smooth non-rigid cage motion: a twist about z plus a bulge.
std::vector<Vec3> twisted(const Mesh& cage, double amount) {
  std::vector<Vec3> out;
  for (const Vec3& v : cage.V) {
    const double a = amount * v.z();
    out.emplace_back((std::cos(a) * v.x() - std::sin(a) * v.y()) * (1 + 0.2 * v.z()),
                     std::sin(a) * v.x() + std::cos(a) * v.y(), v.z());
  }
  return out;
}

constexpr int kPoints = 50000;

void BM_DeformBind(benchmark::State& state) {
  const auto type = static_cast<CoordinateType>(state.range(0));
  const Mesh cage = icosphere_cage();
  const auto pts = points_in_ball(kPoints);
  for (auto _ : state) {
    CageBinding b = bind_to_cage(pts, cage, type);
    benchmark::DoNotOptimize(b.weights.data());
  }
  state.SetLabel(coordinate_type_name(type));
  state.counters["points"] = kPoints;
  state.counters["cage_faces"] = static_cast<double>(cage.F.size());
}
BENCHMARK(BM_DeformBind)
    ->Arg(static_cast<int>(CoordinateType::MeanValue))
    ->Arg(static_cast<int>(CoordinateType::Green))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

void BM_DeformApply(benchmark::State& state) {
  const auto type = static_cast<CoordinateType>(state.range(0));
  const Mesh cage = icosphere_cage();
  const CageBinding b = bind_to_cage(points_in_ball(kPoints), cage, type);
  const std::vector<Vec3> moved = twisted(cage, 0.8);
  std::vector<Vec3> out(kPoints);
  for (auto _ : state) {
    deform_into(b, moved, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(coordinate_type_name(type));
  state.counters["points"] = kPoints;
  state.counters["weight_MB"] = b.weights.size() * 8.0 / 1e6;
}
BENCHMARK(BM_DeformApply)
    ->Arg(static_cast<int>(CoordinateType::MeanValue))
    ->Arg(static_cast<int>(CoordinateType::Green))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
