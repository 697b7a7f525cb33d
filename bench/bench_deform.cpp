// Cage deformation: binding 50k points to a 320-face cage (level-2 icosphere) and deforming them,
// with mean value and Green coordinates. Targets on a 2-core machine: bind <= 1 s, deform <= 10 ms.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "core/coordinates.h"

namespace {

using namespace autocage;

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
  const Mesh cage = make_icosphere(2);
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
  const Mesh cage = make_icosphere(2);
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
