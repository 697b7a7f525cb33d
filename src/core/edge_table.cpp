// The edge table (edge_table.h) by a counting sort: the sides are bucketed by their lower vertex
// in face order, each bucket (a vertex's few edges up) is sorted by the upper vertex and then by
// the side, and the runs of one upper vertex become the edges. Linear in practice, for models of
// millions of faces. Buckets are independent, so they are sorted in threads on large meshes; each
// edge's place is a prefix sum, so the table does not depend on the threads. The counts
// (count_edges) read the same sorted buckets with a key half the size and build no table.
#include "core/edge_table.h"

#include <algorithm>
#include <cassert>
#include <climits>
#include <cstdint>
#include <numeric>

namespace autocage {

namespace {

// Meshes with more vertices than this have their buckets sorted in threads.
constexpr int kParallelVertices = 1 << 16;

// The sides of F (from p to q, p != q), bucketed by their lower vertex in face order, then each
// bucket sorted: bucket a is key[start[a], start[a + 1]), each key make_key(upper vertex, use)
// with use = 2 side + (p < q). The sort fixes the order of keys that hold the side (all distinct).
template <class Key, class MakeKey>
void bucket_sides(const std::vector<Tri>& F, int nv, MakeKey make_key, std::vector<int>& start,
                  std::vector<Key>& key) {
  start.assign(nv + 1, 0);
  for (const Tri& t : F) {
    for (int k = 0; k < 3; ++k) {
      const int p = t[k], q = t[(k + 1) % 3];
      assert(p >= 0 && p < nv && q >= 0 && q < nv);
      if (p != q) ++start[std::min(p, q) + 1];
    }
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  key.resize(start[nv]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < static_cast<int>(F.size()); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int p = F[f][k], q = F[f][(k + 1) % 3];
      if (p != q) key[fill[std::min(p, q)]++] = make_key(std::max(p, q), 2 * (3 * f + k) + (p < q));
    }
  }
#pragma omp parallel for schedule(static) if (nv > kParallelVertices)
  for (int a = 0; a < nv; ++a) std::sort(key.begin() + start[a], key.begin() + start[a + 1]);
}

}  // namespace

int EdgeTable::find(int a, int b) const {
  const std::array<int, 2> key = {std::min(a, b), std::max(a, b)};
  const auto it = std::lower_bound(edges.begin(), edges.end(), key);
  return it != edges.end() && *it == key ? static_cast<int>(it - edges.begin()) : -1;
}

EdgeTable edge_table(const std::vector<Tri>& F, int vertex_count) {
  assert(F.size() < static_cast<size_t>(INT_MAX / 6));  // 2 (3 f + k) + 1 fits an int
  // upper vertex << 32 | use: a bucket sorted by key is sorted by the upper vertex, then the side.
  std::vector<int> start;
  std::vector<uint64_t> key;
  bucket_sides(
      F, vertex_count,
      [](int upper, int use) { return uint64_t(upper) << 32 | static_cast<uint32_t>(use); }, start,
      key);
  const int nv = vertex_count;
  auto upper = [&](int i) { return static_cast<int>(key[i] >> 32); };
  std::vector<int> edges_before(nv + 1, 0);  // then a prefix sum: the first edge of bucket a
#pragma omp parallel for schedule(static) if (nv > kParallelVertices)
  for (int a = 0; a < nv; ++a) {
    int count = 0;
    for (int i = start[a]; i < start[a + 1]; ++i)
      count += i == start[a] || upper(i) != upper(i - 1);
    edges_before[a + 1] = count;
  }
  std::partial_sum(edges_before.begin(), edges_before.end(), edges_before.begin());
  EdgeTable table;
  const int ne = edges_before[nv];
  table.edges.resize(ne);
  table.first.resize(ne + 1);
  table.use.resize(key.size());
#pragma omp parallel for schedule(static) if (nv > kParallelVertices)
  for (int a = 0; a < nv; ++a) {
    int e = edges_before[a];
    for (int i = start[a]; i < start[a + 1]; ++i) {
      if (i == start[a] || upper(i) != upper(i - 1)) {
        table.edges[e] = {a, upper(i)};
        table.first[e++] = i;
      }
      table.use[i] = static_cast<int>(key[i] & 0xffffffffu);
    }
    assert(e == edges_before[a + 1]);
  }
  table.first[ne] = static_cast<int>(key.size());
  return table;
}

EdgeTable edge_table(const Mesh& mesh) {
  return edge_table(mesh.F, static_cast<int>(mesh.V.size()));
}

std::vector<int> side_edges(const EdgeTable& table, int faces) {
  std::vector<int> edge(3 * static_cast<size_t>(faces), -1);
  for (int e = 0; e < table.size(); ++e) {
    for (int i = table.first[e]; i < table.first[e + 1]; ++i) {
      edge[EdgeTable::side(table.use[i])] = e;
    }
  }
  return edge;
}

EdgeCounts count_edges(const Mesh& mesh) {
  // 2 upper vertex + 1 if the side runs from the lower vertex to the upper: all a count needs,
  // and half the memory of the table's keys.
  const int nv = static_cast<int>(mesh.V.size());
  assert(nv < INT_MAX / 2);
  std::vector<int> start;
  std::vector<uint32_t> key;
  bucket_sides(
      mesh.F, nv, [](int upper, int use) { return static_cast<uint32_t>(2 * upper + (use & 1)); },
      start, key);
  // Integer sums and an "and": the same on any number of threads.
  int boundary = 0, nonmanifold = 0, misoriented = 0, odd = 0;
#pragma omp parallel for schedule(static) reduction(+ : boundary, nonmanifold, misoriented, odd) \
    if (nv > kParallelVertices)
  for (int a = 0; a < nv; ++a) {
    for (int i = start[a]; i < start[a + 1];) {
      int j = i, forward = 0;
      while (j < start[a + 1] && key[j] >> 1 == key[i] >> 1) forward += key[j++] & 1;
      const int n = j - i;
      boundary += n == 1;
      nonmanifold += n > 2;
      odd += n % 2;
      misoriented += n >= 2 && 2 * forward != n;
      i = j;
    }
  }
  EdgeCounts counts;
  counts.boundary = boundary;
  counts.nonmanifold = nonmanifold;
  counts.misoriented = misoriented;
  counts.paired = odd == 0;
  return counts;
}

}  // namespace autocage
