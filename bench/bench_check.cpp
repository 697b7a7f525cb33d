// Benchmark of check_cage on large models: the bunny subdivided 1:4 once to four times (15k to
// 940k faces) against one 300-face cage made by the pipeline on the plain bunny. Midpoint
// subdivision keeps the surface, so that cage wraps every level. CheckSubdividedBunny builds the
// model's BVH inside the check (as `autocage check` does); CheckSubdividedBunnyGivenBvh is given
// one (as `autocage generate` gives the pipeline's), which leaves the check's own work. Run:
//   build/bin/autocage_bench --benchmark_filter=Check
#include <benchmark/benchmark.h>

#include <map>

#include "core/bvh.h"
#include "core/check.h"
#include "core/mesh_io.h"
#include "core/pipeline.h"

namespace autocage {
namespace {

const Mesh& subdivided_bunny(int levels) {
  static std::map<int, Mesh> cache;
  auto it = cache.find(levels);
  if (it != cache.end()) return it->second;
  Mesh m = levels == 0 ? read_mesh(AUTOCAGE_ASSETS "/bunny.obj")
                       : subdivide_midpoint(subdivided_bunny(levels - 1));
  return cache.emplace(levels, std::move(m)).first->second;
}

const Mesh& bunny_cage() {
  static const Mesh cage = [] {
    PipelineOptions o;
    o.faces = 300;
    Pipeline p(subdivided_bunny(0), o);
    p.run_to(Stage::Cage);
    return *p.state().cage;
  }();
  return cage;
}

void CheckSubdividedBunny(benchmark::State& state) {
  const Mesh& model = subdivided_bunny(static_cast<int>(state.range(0)));
  const Mesh& cage = bunny_cage();
  CageCheck check;
  for (auto _ : state) {
    check = check_cage(model, cage);
    benchmark::DoNotOptimize(check);
  }
  state.counters["faces"] = static_cast<double>(model.F.size());
  state.counters["valid"] = check.valid();
  for (const auto& [phase, seconds] : check.phase_seconds) state.counters[phase] = seconds;
}
BENCHMARK(CheckSubdividedBunny)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);

void CheckSubdividedBunnyGivenBvh(benchmark::State& state) {
  const Mesh& model = subdivided_bunny(static_cast<int>(state.range(0)));
  const TriangleBvh bvh(model);
  const Mesh& cage = bunny_cage();
  CageCheck check;
  for (auto _ : state) {
    check = check_cage(model, bvh, cage);
    benchmark::DoNotOptimize(check);
  }
  state.counters["faces"] = static_cast<double>(model.F.size());
  state.counters["valid"] = check.valid();
  state.counters["hausdorff"] = check.hausdorff_cage_to_model;
  for (const auto& [phase, seconds] : check.phase_seconds) state.counters[phase] = seconds;
}
BENCHMARK(CheckSubdividedBunnyGivenBvh)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace autocage
