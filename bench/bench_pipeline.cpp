// Benchmarks of every stage on the bunny (StageDecimateDense, StageDecimateVoxelShell: dense cages
// to 300 faces) and of the whole pipeline on subdivided bunnies (3.7k -> 235k faces by default;
// AUTOCAGE_BENCH_LEVELS=5 goes to 3.8M), and LoadMesh: read_mesh of subdivided bunnies written
// to a temporary OFF (format 0) or OBJ (1) file (levels 2 and 4: 58k and 940k faces). Run:
//   build/bin/autocage_bench --benchmark_filter=Stage
//   build/bin/autocage_bench --benchmark_filter=LoadMesh
//   build/bin/autocage_bench --benchmark_filter=Pipeline
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>

#include "core/bv_tree.h"
#include "core/bvh.h"
#include "core/check.h"
#include "core/contract.h"
#include "core/convex_hull.h"
#include "core/decimate.h"
#include "core/mesh_io.h"
#include "core/net.h"
#include "core/pipeline.h"
#include "core/shell.h"

namespace autocage {
namespace {

const Mesh& bunny(int levels = 0) {
  static std::map<int, Mesh> cache;
  auto it = cache.find(levels);
  if (it != cache.end()) return it->second;
  Mesh m =
      levels == 0 ? read_mesh(AUTOCAGE_ASSETS "/bunny.obj") : subdivide_midpoint(bunny(levels - 1));
  return cache.emplace(levels, std::move(m)).first->second;
}

// The bunny's pipeline run to `stage` once, for the benchmarks of the stages after it.
const PipelineState& bunny_state(Stage stage) {
  static std::map<Stage, std::unique_ptr<Pipeline>> cache;
  auto& p = cache[stage];
  if (!p) {
    PipelineOptions o;
    o.faces = 300;
    p = std::make_unique<Pipeline>(bunny(), o);
    p->run_to(stage);
  }
  return p->state();
}

void StageBvhBuild(benchmark::State& state) {
  const Mesh& m = bunny(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(TriangleBvh(m));
  state.counters["faces"] = static_cast<double>(m.F.size());
}
BENCHMARK(StageBvhBuild)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void StageBvTree(benchmark::State& state) {
  const Mesh& m = bunny();
  for (auto _ : state) benchmark::DoNotOptimize(build_bv_tree(m.V, BvOptions{}, BvTreeOptions{}));
}
BENCHMARK(StageBvTree)->Unit(benchmark::kMillisecond);

void StageHull(benchmark::State& state) {
  const BvTree& tree = *bunny_state(Stage::Tree).tree;
  std::vector<Vec3> corners;
  for (int leaf : tree.leaves)
    for (const Vec3& c : tree.nodes[leaf].box.corners()) corners.push_back(c);
  for (auto _ : state) benchmark::DoNotOptimize(convex_hull(corners));
}
BENCHMARK(StageHull)->Unit(benchmark::kMillisecond);

void StageNet(benchmark::State& state) {
  const Mesh& hull = *bunny_state(Stage::Hull).hull;
  const double diagonal = bounding_box(bunny().V).diagonal();
  for (auto _ : state) benchmark::DoNotOptimize(build_net(hull, NetOptions{}, diagonal));
}
BENCHMARK(StageNet)->Unit(benchmark::kMillisecond);

void StageContractIteration(benchmark::State& state) {
  const Mesh& model = bunny();
  const TriangleBvh bvh(model);
  const double diagonal = bounding_box(model.V).diagonal();
  const ContractOptions options;
  const double clearance = clearance_of(PipelineOptions{});
  const ContractState start =
      contract_begin(*bunny_state(Stage::Net).net, bvh, options, diagonal, clearance);
  for (auto _ : state) {
    state.PauseTiming();
    ContractState s = start;
    state.ResumeTiming();
    benchmark::DoNotOptimize(contract_step(s, bvh, options, diagonal, clearance));
  }
}
BENCHMARK(StageContractIteration)->Unit(benchmark::kMillisecond);

void StageCollisionQuery(benchmark::State& state) {
  const Mesh& model = bunny();
  const TriangleBvh bvh(model);
  const Mesh& net = *bunny_state(Stage::Cage).cage;
  const double r = 0.005 * bounding_box(model.V).diagonal();
  for (auto _ : state) {
    int hits = 0;
    for (const Tri& t : net.F)
      hits += bvh.triangle_within(net.V[t[0]], net.V[t[1]], net.V[t[2]], r);
    benchmark::DoNotOptimize(hits);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(net.F.size()));
}
BENCHMARK(StageCollisionQuery)->Unit(benchmark::kMillisecond);

void StageDecimate(benchmark::State& state) {
  const PipelineState& s = bunny_state(Stage::Contract);
  DecimateOptions o;
  o.faces = 300;
  for (auto _ : state) benchmark::DoNotOptimize(decimate_cage(*s.cage, o));
}
BENCHMARK(StageDecimate)->Unit(benchmark::kMillisecond);

// The bunny's contracted net (1.2k faces) subdivided `levels` times: a dense valid cage whose
// faces come in nearly coplanar groups of 4^levels (20k faces at 2 levels, 79k at 3).
const Mesh& dense_bunny_cage(int levels) {
  static std::map<int, Mesh> cache;
  auto it = cache.find(levels);
  if (it != cache.end()) return it->second;
  Mesh m = levels == 0 ? *bunny_state(Stage::Contract).cage
                       : subdivide_midpoint(dense_bunny_cage(levels - 1));
  return cache.emplace(levels, std::move(m)).first->second;
}

// Decimation of a dense cage around the bunny to 300 faces.
void decimate_bunny_cage(benchmark::State& state, const Mesh& cage) {
  DecimateOptions o;
  o.faces = 300;
  DecimateStats stats;
  for (auto _ : state) benchmark::DoNotOptimize(decimate_cage(cage, o, &stats));
  state.counters["faces"] = static_cast<double>(cage.F.size());
  state.counters["collapses"] = stats.collapses;
  state.counters["refused"] = stats.refused;
}

void StageDecimateDense(benchmark::State& state) {
  decimate_bunny_cage(state, dense_bunny_cage(static_cast<int>(state.range(0))));
}
BENCHMARK(StageDecimateDense)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// The bunny's offset shell (cells of 1/80 or 1/120 of the diagonal, 2.5% of it away): a
// dense cage of axis-aligned staircases in exactly coplanar groups (shell.h).
const Mesh& bunny_voxel_shell(int voxels_per_diagonal) {
  static std::map<int, Mesh> cache;
  auto it = cache.find(voxels_per_diagonal);
  if (it != cache.end()) return it->second;
  const double diagonal = bounding_box(bunny().V).diagonal();
  Mesh m = offset_shell(TriangleBvh(bunny()), diagonal, {1.0 / voxels_per_diagonal, 0.025});
  return cache.emplace(voxels_per_diagonal, std::move(m)).first->second;
}

void StageDecimateVoxelShell(benchmark::State& state) {
  decimate_bunny_cage(state, bunny_voxel_shell(static_cast<int>(state.range(0))));
}
BENCHMARK(StageDecimateVoxelShell)->Arg(80)->Arg(120)->Unit(benchmark::kMillisecond);

void StageValidate(benchmark::State& state) {
  const Mesh& cage = *bunny_state(Stage::Cage).cage;
  for (auto _ : state) benchmark::DoNotOptimize(check_cage(bunny(), cage));
}
BENCHMARK(StageValidate)->Unit(benchmark::kMillisecond);

// read_mesh of bunny(levels) from a file written once; the page cache holds it, so this is the
// parsing, not the disk.
void LoadMesh(benchmark::State& state) {
  const int levels = static_cast<int>(state.range(0));
  const std::string format = state.range(1) == 0 ? "off" : "obj";
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("autocage_bench_bunny" + std::to_string(levels) + "." + format))
                               .string();
  write_mesh(path, bunny(levels));
  for (auto _ : state) benchmark::DoNotOptimize(read_mesh(path));
  state.counters["faces"] = static_cast<double>(bunny(levels).F.size());
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(std::filesystem::file_size(path)));
  std::filesystem::remove(path);
}
BENCHMARK(LoadMesh)->ArgsProduct({{2, 4}, {0, 1}})->Unit(benchmark::kMillisecond);

// generate --faces 300, whole pipeline from a loaded mesh to the cage.
void PipelineFaces300(benchmark::State& state) {
  const Mesh& m = bunny(static_cast<int>(state.range(0)));
  PipelineOptions o;
  o.faces = 300;
  for (auto _ : state) {
    Pipeline p(m, o);
    p.run();
    benchmark::DoNotOptimize(p.state().cage);
  }
  state.counters["faces"] = static_cast<double>(m.F.size());
}
BENCHMARK(PipelineFaces300)
    ->DenseRange(0, std::getenv("AUTOCAGE_BENCH_LEVELS")
                        ? std::atoi(std::getenv("AUTOCAGE_BENCH_LEVELS"))
                        : 3)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace autocage
