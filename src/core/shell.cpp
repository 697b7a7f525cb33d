// The offset shell. A cell of a regular grid is solid if it may hold a point within `offset` of the
// model. Its centre decides when it is within offset + half the cell's edge (a point of the cell is
// within offset) or beyond offset + half its diagonal (none is); in between, the cell's eight
// octants are asked the same, down to kNearDepth halvings, where a cube still in doubt counts as
// near. The test stays conservative and leaves empty the cells a sphere about the centre would mark
// but no point of the cell needs, so the shell keeps closer to the model and keeps open gaps and
// holes narrower by a part of a cell. Empty cells reachable from the grid's border are outside;
// every other cell is solid, which fills the model's inside and any cavity, and makes an open model
// or a soup of pieces as good as a closed one. The boundary between solid and outside cells is then
// made 2-manifold by filling cells: around every grid vertex the solid cells of its 2x2x2 block,
// and the empty ones, must each be connected through faces (otherwise two solids touch along an
// edge or at a point only, and the boundary pinches). Filling only adds solid, so the boundary
// keeps to empty cells, which are all at least `offset` from the model. The boundary's grid faces,
// two triangles each, are the shell.
//
// Many separate pieces (ShellOptions::max_components): the solid is closed morphologically before
// the flood, with a cube of 2k+1 cells. The near cells are grown by k, the cells outside that
// growth are found from the border, and they are grown back by k over the cells that are not
// near the model. A gap narrower than about 2k cells between two pieces stays solid, so the
// pieces join, and the boundary still only runs along cells that are not near the model. k
// doubles until the pieces are few enough. The first closing grows the grid by the largest k, so
// that no growth meets the border; the cells keep their places, so nothing is measured again.
#include "core/shell.h"

#include <array>
#include <cmath>
#include <cstdint>

#include "core/errors.h"

namespace autocage {

namespace {

constexpr uint8_t kEmpty = 0, kSolid = 1, kOutside = 2;

// Halvings of a cell that the near test may make (see the top).
constexpr int kNearDepth = 2;

// Blocks of 2x2x2 cells around a grid vertex: bit (x | y << 1 | z << 2) is the cell at that
// offset. Cells sharing a face differ in one bit.
bool block_connected(int mask) {
  if (mask == 0) return true;
  int seen = mask & -mask;  // the lowest set bit
  for (bool grew = true; grew;) {
    grew = false;
    for (int b = 0; b < 8; ++b) {
      if (!(seen >> b & 1)) continue;
      for (int axis = 0; axis < 3; ++axis) {
        const int n = b ^ (1 << axis);
        if ((mask >> n & 1) && !(seen >> n & 1)) {
          seen |= 1 << n;
          grew = true;
        }
      }
    }
  }
  return seen == mask;
}

bool block_manifold(int mask) { return block_connected(mask) && block_connected(~mask & 0xFF); }

// For each block, the smallest superset whose boundary is a disc (itself if it is one already).
std::array<uint8_t, 256> make_fill_table() {
  std::array<uint8_t, 256> fill{};
  for (int m = 0; m < 256; ++m) {
    int best = 0xFF;
    for (int s = 0; s < 256; ++s) {
      if ((s & m) != m || !block_manifold(s)) continue;
      if (__builtin_popcount(s) < __builtin_popcount(best)) best = s;
    }
    fill[m] = static_cast<uint8_t>(best);
  }
  return fill;
}

class Grid {
 public:
  Grid(const Aabb& box, double h) : h_(h), origin_(box.min) {
    const Vec3 e = box.extent();
    n_ = {static_cast<int>(std::ceil(e.x() / h)), static_cast<int>(std::ceil(e.y() / h)),
          static_cast<int>(std::ceil(e.z() / h))};
    for (int& n : n_) n = std::max(n, 3);
  }

  // This grid with p more cells on every side: the same cells, shifted in index by p.
  Grid grown(int p) const {
    Grid g = *this;
    g.origin_ -= Vec3::Constant(p * h_);
    for (int& n : g.n_) n += 2 * p;
    return g;
  }

  long long cells() const { return static_cast<long long>(n_[0]) * n_[1] * n_[2]; }
  int n(int axis) const { return n_[axis]; }
  int index(int i, int j, int k) const { return (k * n_[1] + j) * n_[0] + i; }
  Vec3 corner(int i, int j, int k) const { return origin_ + h_ * Vec3(i, j, k); }
  Vec3 centre(int i, int j, int k) const { return origin_ + h_ * Vec3(i + 0.5, j + 0.5, k + 0.5); }
  // The cell holding p, clamped to the grid.
  std::array<int, 3> locate(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a) {
      const int i = static_cast<int>(std::floor((p[a] - origin_[a]) / h_));
      c[a] = std::clamp(i, 0, n_[a] - 1);
    }
    return c;
  }

 private:
  double h_;
  Vec3 origin_;
  std::array<int, 3> n_{};
};

// Marks as outside every non-solid cell reachable from the border through faces; returns how
// many non-solid cells are enclosed (and turns them solid).
int flood_outside(const Grid& g, std::vector<uint8_t>& cell) {
  for (uint8_t& c : cell) {
    if (c == kOutside) c = kEmpty;
  }
  std::vector<int> queue;
  const int nx = g.n(0), ny = g.n(1), nz = g.n(2);
  auto seed = [&](int i, int j, int k) {
    const int id = g.index(i, j, k);
    if (cell[id] == kEmpty) {
      cell[id] = kOutside;
      queue.push_back(id);
    }
  };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      seed(i, j, 0);
      seed(i, j, nz - 1);
    }
  }
  for (int k = 0; k < nz; ++k) {
    for (int i = 0; i < nx; ++i) {
      seed(i, 0, k);
      seed(i, ny - 1, k);
    }
    for (int j = 0; j < ny; ++j) {
      seed(0, j, k);
      seed(nx - 1, j, k);
    }
  }
  const int stride[3] = {1, nx, nx * ny};
  for (size_t q = 0; q < queue.size(); ++q) {
    const int id = queue[q];
    const int i = id % nx, j = (id / nx) % ny, k = id / (nx * ny);
    const int at[3] = {i, j, k};
    for (int a = 0; a < 3; ++a) {
      for (int s = -1; s <= 1; s += 2) {
        const int c = at[a] + s;
        if (c < 0 || c >= g.n(a)) continue;
        const int nid = id + s * stride[a];
        if (cell[nid] == kEmpty) {
          cell[nid] = kOutside;
          queue.push_back(nid);
        }
      }
    }
  }
  int enclosed = 0;
  for (uint8_t& c : cell) {
    if (c == kEmpty) {
      c = kSolid;
      ++enclosed;
    }
  }
  return enclosed;
}

// Fills cells until every interior grid vertex's block is a disc. `dirty` lists the grid
// vertices (as i, j, k of the block's far corner cell) to look at first; changes spread.
int make_manifold(const Grid& g, std::vector<uint8_t>& cell,
                  std::vector<std::array<int, 3>> dirty) {
  static const std::array<uint8_t, 256> fill = make_fill_table();
  int filled = 0;
  // A grid vertex (i, j, k) with 1 <= i < nx: its block is the cells i-1..i, j-1..j, k-1..k.
  auto inside = [&](int i, int j, int k) {
    return i >= 1 && j >= 1 && k >= 1 && i < g.n(0) && j < g.n(1) && k < g.n(2);
  };
  while (!dirty.empty()) {
    const auto [i, j, k] = dirty.back();
    dirty.pop_back();
    if (!inside(i, j, k)) continue;
    int mask = 0;
    for (int b = 0; b < 8; ++b) {
      const int id = g.index(i - 1 + (b & 1), j - 1 + (b >> 1 & 1), k - 1 + (b >> 2 & 1));
      if (cell[id] == kSolid) mask |= 1 << b;
    }
    const int add = fill[mask] & ~mask;
    if (!add) continue;
    for (int b = 0; b < 8; ++b) {
      if (!(add >> b & 1)) continue;
      const int ci = i - 1 + (b & 1), cj = j - 1 + (b >> 1 & 1), ck = k - 1 + (b >> 2 & 1);
      cell[g.index(ci, cj, ck)] = kSolid;
      ++filled;
      for (int c = 0; c < 8; ++c)
        dirty.push_back({ci + (c & 1), cj + (c >> 1 & 1), ck + (c >> 2 & 1)});
    }
  }
  return filled;
}

// Fills the inside, then fills cells until the boundary is a manifold; filling can enclose
// empty cells, which the next flood turns solid, and so on until nothing changes. Returns the
// cells filled for the manifold.
int fill_and_flood(const Grid& g, std::vector<uint8_t>& cell) {
  const int nx = g.n(0), ny = g.n(1);
  flood_outside(g, cell);
  std::vector<std::array<int, 3>> dirty;
  for (int k = 1; k < g.n(2); ++k) {
    for (int j = 1; j < ny; ++j) {
      for (int i = 1; i < nx; ++i) dirty.push_back({i, j, k});
    }
  }
  int filled = 0;
  for (;;) {
    filled += make_manifold(g, cell, std::move(dirty));
    dirty.clear();
    // Re-flood: cells the fill enclosed turn solid; their blocks need a new look.
    std::vector<uint8_t> before = cell;
    if (flood_outside(g, cell) == 0) break;
    for (size_t id = 0; id < cell.size(); ++id) {
      if (before[id] == kSolid || cell[id] != kSolid) continue;
      const int i = id % nx, j = (id / nx) % ny, k = static_cast<int>(id / (nx * ny));
      for (int c = 0; c < 8; ++c)
        dirty.push_back({i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1)});
    }
  }
  return filled;
}

// The boundary: a quad wherever a solid cell meets an outside one, wound outward. `solid`: the
// solid cells counted.
Mesh boundary_mesh(const Grid& g, const std::vector<uint8_t>& cell, int* solid_cells) {
  const int nx = g.n(0), ny = g.n(1);
  Mesh shell;
  const int vx = nx + 1, vy = ny + 1;
  std::vector<int> vertex_id(static_cast<size_t>(vx) * vy * (g.n(2) + 1), -1);
  auto vertex = [&](int i, int j, int k) {
    int& id = vertex_id[(static_cast<size_t>(k) * vy + j) * vx + i];
    if (id < 0) {
      id = static_cast<int>(shell.V.size());
      shell.V.push_back(g.corner(i, j, k));
    }
    return id;
  };
  int solid = 0;
  for (int k = 0; k < g.n(2); ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        if (cell[g.index(i, j, k)] != kSolid) continue;
        ++solid;
        for (int a = 0; a < 3; ++a) {
          const int u = (a + 1) % 3, w = (a + 2) % 3;  // e_u x e_w = e_a
          for (int s = 0; s < 2; ++s) {
            int nb[3] = {i, j, k};
            nb[a] += s ? 1 : -1;
            // Cells off the grid count as outside (filling never reaches them in practice: the
            // grid has two empty layers beyond the reach of the model).
            const bool off = nb[a] < 0 || nb[a] >= g.n(a);
            if (!off && cell[g.index(nb[0], nb[1], nb[2])] != kOutside) continue;
            int base[3] = {i, j, k};
            base[a] += s;  // the face's plane
            int c[4][3];
            for (int q = 0; q < 4; ++q) {
              std::copy(base, base + 3, c[q]);
              c[q][u] += (q == 1 || q == 2);
              c[q][w] += (q >= 2);
            }
            int id[4];
            for (int q = 0; q < 4; ++q) id[q] = vertex(c[q][0], c[q][1], c[q][2]);
            if (s) {
              shell.F.push_back({id[0], id[1], id[2]});
              shell.F.push_back({id[0], id[2], id[3]});
            } else {
              shell.F.push_back({id[0], id[2], id[1]});
              shell.F.push_back({id[0], id[3], id[2]});
            }
          }
        }
      }
    }
  }
  *solid_cells = solid;
  return shell;
}

// Grows `mask` (1: set) by k cells along each axis in turn: a cube of 2k+1 cells.
void dilate(const Grid& g, std::vector<uint8_t>& mask, int k) {
  const int n[3] = {g.n(0), g.n(1), g.n(2)};
  const int stride[3] = {1, n[0], n[0] * n[1]};
  std::vector<int> sum;
  std::vector<uint8_t> line;
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    sum.assign(n[a] + 1, 0);
    line.assign(n[a], 0);
    for (int y = 0; y < n[w]; ++y) {
      for (int x = 0; x < n[u]; ++x) {
        const int base = x * stride[u] + y * stride[w];
        for (int i = 0; i < n[a]; ++i) sum[i + 1] = sum[i] + mask[base + i * stride[a]];
        for (int i = 0; i < n[a]; ++i) {
          const int lo = std::max(0, i - k), hi = std::min(n[a], i + k + 1);
          line[i] = sum[hi] - sum[lo] > 0;
        }
        for (int i = 0; i < n[a]; ++i) mask[base + i * stride[a]] = line[i];
      }
    }
  }
}

// Morphological closing of the solid (the near cells) by a cube of 2k+1 cells; see the top.
void close_gaps(const Grid& g, std::vector<uint8_t>& cell, int k) {
  std::vector<uint8_t> grown(cell.size());
  for (size_t id = 0; id < cell.size(); ++id) grown[id] = cell[id] == kSolid;
  dilate(g, grown, k);
  std::vector<uint8_t> state(cell.size());
  for (size_t id = 0; id < cell.size(); ++id) state[id] = grown[id] ? kSolid : kEmpty;
  flood_outside(g, state);
  std::vector<uint8_t> outside(cell.size());
  for (size_t id = 0; id < cell.size(); ++id) outside[id] = state[id] == kOutside;
  dilate(g, outside, k);
  for (size_t id = 0; id < cell.size(); ++id) {
    if (cell[id] != kSolid) cell[id] = outside[id] ? kEmpty : kSolid;
  }
}

// The cells of grid `g` placed in g.grown(p); the new cells are empty.
std::vector<uint8_t> grow_cells(const Grid& g, const std::vector<uint8_t>& cell, int p) {
  const Grid big = g.grown(p);
  std::vector<uint8_t> out(static_cast<size_t>(big.cells()), kEmpty);
  for (int k = 0; k < g.n(2); ++k) {
    for (int j = 0; j < g.n(1); ++j) {
      for (int i = 0; i < g.n(0); ++i) out[big.index(i + p, j + p, k + p)] = cell[g.index(i, j, k)];
    }
  }
  return out;
}

// May the cube of centre p and half-edge `half` hold a point within `offset` of the model? The
// ball of radius `half` about p lies in the cube, and the cube in the ball of radius sqrt(3) half;
// between them the octants are asked, down to `depth` more halvings.
bool cube_near(const TriangleBvh& bvh, const Vec3& p, double half, double offset, int depth) {
  const double beyond = offset + std::sqrt(3.0) * half;
  if (!bvh.any_within(p, beyond * beyond)) return false;
  const double within = offset + half;
  if (depth == 0 || bvh.any_within(p, within * within)) return true;
  const double q = 0.5 * half;
  for (int c = 0; c < 8; ++c) {
    const Vec3 at = p + Vec3(c & 1 ? q : -q, c & 2 ? q : -q, c & 4 ? q : -q);
    if (cube_near(bvh, at, q, offset, depth - 1)) return true;
  }
  return false;
}

// Pieces of the solid, through faces.
int count_components(const Grid& g, const std::vector<uint8_t>& cell) {
  const int nx = g.n(0), ny = g.n(1);
  const int stride[3] = {1, nx, nx * ny};
  std::vector<uint8_t> seen(cell.size(), 0);
  std::vector<int> queue;
  int pieces = 0;
  for (size_t start = 0; start < cell.size(); ++start) {
    if (cell[start] != kSolid || seen[start]) continue;
    ++pieces;
    seen[start] = 1;
    queue.assign(1, static_cast<int>(start));
    for (size_t q = 0; q < queue.size(); ++q) {
      const int id = queue[q];
      const int at[3] = {id % nx, (id / nx) % ny, id / (nx * ny)};
      for (int a = 0; a < 3; ++a) {
        for (int s = -1; s <= 1; s += 2) {
          const int c = at[a] + s;
          if (c < 0 || c >= g.n(a)) continue;
          const int nid = id + s * stride[a];
          if (cell[nid] == kSolid && !seen[nid]) {
            seen[nid] = 1;
            queue.push_back(nid);
          }
        }
      }
    }
  }
  return pieces;
}

// The cell's edge, relative to the diagonal, that the options mean.
double cell_of(const ShellOptions& options) { return options.cell.value_or(kShellCell); }

// No point of a cell whose centre is further than this from the model is within the offset of it.
double reach_of(const ShellOptions& options, double diagonal) {
  const double h = cell_of(options) * diagonal;
  return options.offset * diagonal + 0.5 * std::sqrt(3.0) * h;
}

// The grid of the shell: the model's box with two empty layers beyond the reach (a closing
// grows the grid by its own reach).
Grid shell_grid(const TriangleBvh& bvh, double diagonal, const ShellOptions& options) {
  const double h = cell_of(options) * diagonal, r = reach_of(options, diagonal);
  Aabb box = bvh.bounds();
  box.min -= Vec3::Constant(r + 2 * h);
  box.max += Vec3::Constant(r + 2 * h);
  return Grid(box, h);
}

}  // namespace

long long shell_grid_cells(const TriangleBvh& bvh, double diagonal, const ShellOptions& options) {
  return shell_grid(bvh, diagonal, options).cells();
}

Mesh offset_shell(const TriangleBvh& bvh, double diagonal, const ShellOptions& options,
                  ShellStats* stats, ShellCells* cells) {
  if (!(cell_of(options) >= kFinestShellCell && cell_of(options) <= 1)) {
    throw OptionError("shell cell must be in [0.001, 1] of the diagonal");
  }
  if (!(options.offset >= 0 && options.offset <= 1)) {
    throw OptionError("shell offset must be in [0, 1] of the diagonal");
  }
  const double h = cell_of(options) * diagonal;
  const double offset = options.offset * diagonal;
  const double r = reach_of(options, diagonal);
  const int most_pieces = options.max_components.value_or(0);
  if (most_pieces < 0) throw OptionError("shell max_components must be at least 0");
  Grid g = shell_grid(bvh, diagonal, options);
  if (g.cells() > kMaxShellCells) {
    throw OptionError("shell grid of " + std::to_string(g.cells()) +
                      " cells is too fine (at most 16M): raise the cell size");
  }
  std::vector<uint8_t> cell(static_cast<size_t>(g.cells()), kEmpty);

  // Cells within reach of a triangle's box are candidates; one distance query each decides. The
  // cells the boxes meet are marked (in threads: millions of triangles take a while; every thread
  // writes the same 1), then grown by the reach in cells: a few more candidates than the grown
  // boxes would meet, the same solid cells, and a dense model's triangles mark a cell or two each
  // rather than the 27 about it.
  // The triangles are read in the BVH's order, whose corners lie near each other in memory (the
  // mesh's own order may scatter them: on millions of faces the loads were most of this loop).
  std::vector<uint8_t> marked(cell.size(), 0);
  const long triangles = static_cast<long>(bvh.triangles());
#pragma omp parallel for schedule(static)
  for (long slot = 0; slot < triangles; ++slot) {
    Aabb tb;
    for (int k = 0; k < 3; ++k) tb.extend(bvh.corner(static_cast<int>(slot), k));
    const auto lo = g.locate(tb.min), hi = g.locate(tb.max);
    for (int k = lo[2]; k <= hi[2]; ++k) {
      for (int j = lo[1]; j <= hi[1]; ++j) {
        for (int i = lo[0]; i <= hi[0]; ++i) {
          uint8_t& m = marked[g.index(i, j, k)];
#pragma omp atomic write
          m = 1;
        }
      }
    }
  }
  // floor(x - r) >= floor(x) - ceil(r), and one more cell for the rounding of either.
  dilate(g, marked, static_cast<int>(std::ceil(r / h)) + 1);
  std::vector<int> candidates;
  for (size_t id = 0; id < marked.size(); ++id) {
    if (marked[id]) candidates.push_back(static_cast<int>(id));
  }
  marked = {};
  const int nx = g.n(0), ny = g.n(1);
  const long long count = static_cast<long long>(candidates.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (long long c = 0; c < count; ++c) {
    const int id = candidates[c];
    const Vec3 p = g.centre(id % nx, (id / nx) % ny, id / (nx * ny));
    if (cube_near(bvh, p, 0.5 * h, offset, kNearDepth)) cell[id] = kSolid;
  }

  std::vector<uint8_t> near = cell;
  int closing = 0, components = 0, genus = 0, filled = 0, solid = 0;
  Mesh shell;
  for (;;) {
    if (closing == 1) {
      // Room for every closing to come: the grown solid must not reach the border.
      near = grow_cells(g, near, kMaxShellClosing);
      g = g.grown(kMaxShellClosing);
    }
    cell = near;
    if (closing > 0) close_gaps(g, cell, closing);
    filled = fill_and_flood(g, cell);
    shell = boundary_mesh(g, cell, &solid);
    components = count_components(g, cell);
    // Closed triangle mesh: E = 3F/2, and V - E + F = 2 (pieces - handles).
    const long long euler =
        static_cast<long long>(shell.V.size()) - static_cast<long long>(shell.F.size()) / 2;
    genus = static_cast<int>(components - euler / 2);
    // A handle needs faces as a piece does.
    if (most_pieces <= 0 || components + genus <= most_pieces || closing >= kMaxShellClosing) {
      break;
    }
    closing = closing == 0 ? 1 : 2 * closing;
  }
  if (stats) {
    stats->cell = cell_of(options);
    stats->nx = g.n(0);
    stats->ny = g.n(1);
    stats->nz = g.n(2);
    stats->solid_cells = solid;
    stats->filled_cells = filled;
    stats->components = components;
    stats->genus = genus;
    stats->closing = closing;
  }
  if (cells) {
    *cells = ShellCells{};
    cells->origin = g.corner(0, 0, 0);
    cells->size = h;
    for (int k = 0; k < g.n(2); ++k) {
      for (int j = 0; j < g.n(1); ++j) {
        for (int i = 0; i < g.n(0); ++i) {
          const int id = g.index(i, j, k);
          if (near[id] == kSolid) {
            cells->near.push_back({i, j, k});
          } else if (cell[id] == kSolid) {
            cells->filled.push_back({i, j, k});
          }
        }
      }
    }
  }
  return shell;
}

}  // namespace autocage
