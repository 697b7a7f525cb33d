// Benchmarks of every stage on the bunny (StageDecimateDense, StageDecimateVoxelShell: dense cages
// to 300 faces) and of the whole pipeline on subdivided bunnies (3.7k -> 235k faces by default;
// AUTOCAGE_BENCH_LEVELS=5 goes to 3.8M). Run:
//   build/bin/autocage_bench --benchmark_filter=Stage
//   build/bin/autocage_bench --benchmark_filter=Pipeline
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <map>
#include <tuple>

#include "core/bv_tree.h"
#include "core/bvh.h"
#include "core/check.h"
#include "core/contract.h"
#include "core/convex_hull.h"
#include "core/decimate.h"
#include "core/mesh_io.h"
#include "core/net.h"
#include "core/pipeline.h"

namespace autocage {
namespace {

const Mesh& bunny(int levels = 0) {
  static std::map<int, Mesh> cache;
  auto it = cache.find(levels);
  if (it != cache.end()) return it->second;
  Mesh m = levels == 0 ? read_mesh(AUTOCAGE_ASSETS "/bunny.obj") : subdivide_midpoint(bunny(levels - 1));
  return cache.emplace(levels, std::move(m)).first->second;
}

// The bunny's pipeline run to `stage` once, for the benchmarks of the stages after it.
const PipelineState& bunny_state(Stage stage) {
  static std::map<Stage, std::unique_ptr<Pipeline>> cache;
  auto& p = cache[stage];
  if (!p) {
    PipelineOptions o;
    o.decimate.faces = 300;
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
  const ContractState start = contract_begin(*bunny_state(Stage::Net).net, bvh, options, diagonal);
  for (auto _ : state) {
    state.PauseTiming();
    ContractState s = start;
    state.ResumeTiming();
    benchmark::DoNotOptimize(contract_step(s, bvh, options, diagonal));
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
    for (const Tri& t : net.F) hits += bvh.triangle_within(net.V[t[0]], net.V[t[1]], net.V[t[2]], r);
    benchmark::DoNotOptimize(hits);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(net.F.size()));
}
BENCHMARK(StageCollisionQuery)->Unit(benchmark::kMillisecond);

void StageDecimate(benchmark::State& state) {
  const Mesh& model = bunny();
  const TriangleBvh bvh(model);
  const PipelineState& s = bunny_state(Stage::Contract);
  const double clearance = 0.005 * bounding_box(model.V).diagonal();
  DecimateOptions o;
  o.faces = 300;
  for (auto _ : state) benchmark::DoNotOptimize(decimate_cage(*s.cage, bvh, clearance, o));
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

void StageDecimateDense(benchmark::State& state) {
  const Mesh& model = bunny();
  const TriangleBvh bvh(model);
  const Mesh& cage = dense_bunny_cage(static_cast<int>(state.range(0)));
  const double clearance = 0.005 * bounding_box(model.V).diagonal();
  DecimateOptions o;
  o.faces = 300;
  DecimateStats stats;
  for (auto _ : state) benchmark::DoNotOptimize(decimate_cage(cage, bvh, clearance, o, &stats));
  state.counters["faces"] = static_cast<double>(cage.F.size());
  state.counters["collapses"] = stats.collapses;
  state.counters["refused"] = stats.refused;
}
BENCHMARK(StageDecimateDense)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// The boundary of a union of unit voxels scaled by h: every square between a filled and an empty
// voxel as two triangles, counter-clockwise seen from outside. `filled` must not put two voxels
// edge to edge or corner to corner without a voxel between them (the shell is then 2-manifold).
template <class Filled>
Mesh voxel_shell(const Filled& filled, int nx, int ny, int nz, double h) {
  Mesh m;
  std::map<std::tuple<int, int, int>, int> index;
  auto vertex = [&](int i, int j, int k) {
    auto [it, added] = index.emplace(std::make_tuple(i, j, k), static_cast<int>(m.V.size()));
    if (added) m.V.emplace_back(h * i, h * j, h * k);
    return it->second;
  };
  auto inside = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz && filled(i, j, k);
  };
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        if (!inside(i, j, k)) continue;
        for (int axis = 0; axis < 3; ++axis) {
          for (int side = 0; side < 2; ++side) {
            int c[3] = {i, j, k};
            c[axis] += side ? 1 : -1;
            if (inside(c[0], c[1], c[2])) continue;
            // The square's corners, counter-clockwise seen from the empty voxel.
            const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
            int p[4][3];
            for (int q = 0; q < 4; ++q) {
              p[q][0] = i;
              p[q][1] = j;
              p[q][2] = k;
              p[q][axis] += side;
            }
            p[1][a1] += 1;
            p[2][a1] += 1;
            p[2][a2] += 1;
            p[3][a2] += 1;
            int v[4];
            for (int q = 0; q < 4; ++q) v[q] = vertex(p[q][0], p[q][1], p[q][2]);
            if (side) {
              m.F.push_back({v[0], v[1], v[2]});
              m.F.push_back({v[0], v[2], v[3]});
            } else {
              m.F.push_back({v[0], v[2], v[1]});
              m.F.push_back({v[0], v[3], v[2]});
            }
          }
        }
      }
    }
  }
  return m;
}

// (As in tests/core/decimate_test.cpp.) The voxels (edge h) within `offset` of the model or
// enclosed by those, their boundary as a cage: the kind of dense offset surface the pipeline can
// feed decimation. A 2x2x2 block whose filled or empty voxels fall apart (they would meet at an
// edge or a corner only) is filled whole, until none is left, so the shell is 2-manifold.
Mesh voxel_offset_shell(const Mesh& model, double h, double offset) {
  const TriangleBvh bvh(model);
  Aabb box = bounding_box(model.V);
  const Vec3 origin = box.min - Vec3::Constant(offset + 2 * h);
  const Vec3 size = box.extent() + Vec3::Constant(2 * offset + 4 * h);
  const int nx = static_cast<int>(std::ceil(size.x() / h)),
            ny = static_cast<int>(std::ceil(size.y() / h)),
            nz = static_cast<int>(std::ceil(size.z() / h));
  auto id = [&](int i, int j, int k) { return (static_cast<size_t>(k) * ny + j) * nx + i; };
  std::vector<char> filled(static_cast<size_t>(nx) * ny * nz, 0);  // 1: near the model
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec3 c = origin + h * Vec3(i + 0.5, j + 0.5, k + 0.5);
        filled[id(i, j, k)] = bvh.closest_point(c, offset * offset).face >= 0;
      }
  // Everything not reachable from the grid's border through far voxels is filled.
  std::vector<char> outside(filled.size(), 0);
  std::vector<std::array<int, 3>> stack = {{0, 0, 0}};
  outside[0] = 1;
  while (!stack.empty()) {
    const auto [i, j, k] = stack.back();
    stack.pop_back();
    const int step[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const auto& d : step) {
      const int a = i + d[0], b = j + d[1], c = k + d[2];
      if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz) continue;
      const size_t n = id(a, b, c);
      if (filled[n] || outside[n]) continue;
      outside[n] = 1;
      stack.push_back({a, b, c});
    }
  }
  for (size_t n = 0; n < filled.size(); ++n) filled[n] = !outside[n];
  auto block_falls_apart = [](int bits) {
    for (int value = 0; value < 2; ++value) {
      int members = 0, first = -1;
      for (int b = 0; b < 8; ++b) {
        if (((bits >> b) & 1) == value) {
          ++members;
          if (first < 0) first = b;
        }
      }
      if (members == 0) continue;
      int reached = 1 << first, grown = 0;
      while (grown != reached) {
        grown = reached;
        for (int b = 0; b < 8; ++b) {
          if (!((reached >> b) & 1)) continue;
          for (int axis = 0; axis < 3; ++axis) {
            const int o = b ^ (1 << axis);
            if (((bits >> o) & 1) == value) reached |= 1 << o;
          }
        }
      }
      if (__builtin_popcount(reached) != members) return true;
    }
    return false;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (int k = 0; k + 1 < nz; ++k)
      for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
          int bits = 0;
          for (int b = 0; b < 8; ++b)
            bits |= filled[id(i + (b & 1), j + (b >> 1 & 1), k + (b >> 2))] << b;
          if (bits == 0 || bits == 255 || !block_falls_apart(bits)) continue;
          for (int b = 0; b < 8; ++b) filled[id(i + (b & 1), j + (b >> 1 & 1), k + (b >> 2))] = 1;
          changed = true;
        }
  }
  Mesh shell =
      voxel_shell([&](int i, int j, int k) { return filled[id(i, j, k)] != 0; }, nx, ny, nz, h);
  for (Vec3& v : shell.V) v += origin;
  return shell;
}

// The bunny's voxel offset shell (voxels of 1/80 or 1/120 of the diagonal, 2.5% of it away): a
// dense cage of axis-aligned staircases, 21k or 48k faces, in exactly coplanar groups.
const Mesh& bunny_voxel_shell(int voxels_per_diagonal) {
  static std::map<int, Mesh> cache;
  auto it = cache.find(voxels_per_diagonal);
  if (it != cache.end()) return it->second;
  const double diagonal = bounding_box(bunny().V).diagonal();
  Mesh m = voxel_offset_shell(bunny(), diagonal / voxels_per_diagonal, 0.025 * diagonal);
  return cache.emplace(voxels_per_diagonal, std::move(m)).first->second;
}

void StageDecimateVoxelShell(benchmark::State& state) {
  const Mesh& model = bunny();
  const TriangleBvh bvh(model);
  const Mesh& cage = bunny_voxel_shell(static_cast<int>(state.range(0)));
  const double clearance = 0.005 * bounding_box(model.V).diagonal();
  DecimateOptions o;
  o.faces = 300;
  DecimateStats stats;
  for (auto _ : state) benchmark::DoNotOptimize(decimate_cage(cage, bvh, clearance, o, &stats));
  state.counters["faces"] = static_cast<double>(cage.F.size());
  state.counters["collapses"] = stats.collapses;
  state.counters["refused"] = stats.refused;
}
BENCHMARK(StageDecimateVoxelShell)->Arg(80)->Arg(120)->Unit(benchmark::kMillisecond);

void StageValidate(benchmark::State& state) {
  const Mesh& cage = *bunny_state(Stage::Cage).cage;
  for (auto _ : state) benchmark::DoNotOptimize(check_cage(bunny(), cage));
}
BENCHMARK(StageValidate)->Unit(benchmark::kMillisecond);

// generate --faces 300, whole pipeline from a loaded mesh to the cage.
void PipelineFaces300(benchmark::State& state) {
  const Mesh& m = bunny(static_cast<int>(state.range(0)));
  PipelineOptions o;
  o.decimate.faces = 300;
  for (auto _ : state) {
    Pipeline p(m, o);
    p.run();
    benchmark::DoNotOptimize(p.state().cage);
  }
  state.counters["faces"] = static_cast<double>(m.F.size());
}
BENCHMARK(PipelineFaces300)
    ->DenseRange(0, std::getenv("AUTOCAGE_BENCH_LEVELS") ? std::atoi(std::getenv("AUTOCAGE_BENCH_LEVELS")) : 3)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace autocage
