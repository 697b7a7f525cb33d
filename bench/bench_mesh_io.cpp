// Benchmark of read_mesh on large files of each format: the bunny subdivided 1:4 four times
// (940k triangles) written by the project's own writers as OBJ, binary and ASCII PLY, GLB, and
// as OBJ quads (each triangle cut into three around its centroid: 2.8M quads, which tinyobjloader
// triangulates). The files are made once in a temporary folder, removed at exit. Run:
//   build/bin/autocage_bench --benchmark_filter=ReadMesh
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "core/mesh_io.h"
#include "core/ply_io.h"

namespace autocage {
namespace {

namespace fs = std::filesystem;

const Mesh& subdivided_bunny() {
  static const Mesh m = [] {
    Mesh bunny = read_mesh(AUTOCAGE_ASSETS "/bunny.obj");
    for (int level = 0; level < 4; ++level) bunny = subdivide_midpoint(bunny);
    return bunny;
  }();
  return m;
}

// The OBJ text of the mesh with each triangle cut into three quads at its centroid and its edges'
// midpoints.
std::string quad_obj(const Mesh& m) {
  std::vector<Vec3> V = m.V;
  std::map<std::pair<int, int>, int> midpoints;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto [it, added] = midpoints.emplace(key, static_cast<int>(V.size()));
    if (added) V.push_back(0.5 * (m.V[a] + m.V[b]));
    return it->second;
  };
  std::string faces;
  for (const Tri& t : m.F) {
    const int c = static_cast<int>(V.size());
    V.push_back((m.V[t[0]] + m.V[t[1]] + m.V[t[2]]) / 3.0);
    const int m01 = midpoint(t[0], t[1]), m12 = midpoint(t[1], t[2]), m20 = midpoint(t[2], t[0]);
    const int quads[3][4] = {{t[0], m01, c, m20}, {t[1], m12, c, m01}, {t[2], m20, c, m12}};
    for (const auto& q : quads) {
      faces += "f";
      for (int v : q) (faces += ' ') += std::to_string(v + 1);
      faces += '\n';
    }
  }
  std::string text;
  char line[96];
  for (const Vec3& p : V) {
    std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", p.x(), p.y(), p.z());
    text += line;
  }
  return text + faces;
}

// The files, written on first use.
class Files {
 public:
  static const std::string& get(const std::string& name) {
    static Files files;
    auto it = files.paths_.find(name);
    if (it != files.paths_.end()) return it->second;
    const std::string path = (files.dir_ / name).string();
    const Mesh& m = subdivided_bunny();
    if (name == "quads.obj")
      write_file_atomic(path, quad_obj(m));
    else if (name == "ascii.ply")
      write_file_atomic(path, format_ply(m, PlyEncoding::Ascii));
    else
      write_mesh(path, m);
    return files.paths_.emplace(name, path).first->second;
  }

 private:
  Files() : dir_(fs::temp_directory_path() / ("autocage_bench_io_" + std::to_string(::getpid()))) {
    fs::create_directories(dir_);
  }
  ~Files() { fs::remove_all(dir_); }
  fs::path dir_;
  std::map<std::string, std::string> paths_;
};

void ReadMesh(benchmark::State& state, const std::string& file) {
  const std::string& path = Files::get(file);
  Mesh m;
  for (auto _ : state) {
    m = read_mesh(path);
    benchmark::DoNotOptimize(m);
  }
  state.counters["faces"] = static_cast<double>(m.F.size());
  state.counters["MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
}
BENCHMARK_CAPTURE(ReadMesh, obj, std::string("triangles.obj"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadMesh, obj_quads, std::string("quads.obj"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadMesh, ply_binary, std::string("binary.ply"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadMesh, ply_ascii, std::string("ascii.ply"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadMesh, glb, std::string("mesh.glb"))->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace autocage
