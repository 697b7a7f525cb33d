// Mean value and Green coordinates of points with respect to a closed triangle cage.
//
// Mean value coordinates (Ju, Schaefer, Warren 2005). Project the cage onto the unit sphere
// around x. For a face with unit directions u_0, u_1, u_2 towards its corners (distances d_i),
// the mean vector of its spherical triangle is m = 1/2 sum_i theta_i n_i, where theta_i is the
// arc of the side opposite corner i and n_i the unit normal of that side's plane. Writing
// m = sum_i w'_i u_i gives the face's share of corner i's weight, w_i = w'_i / d_i. With
// c_i = u_{i+1} x u_{i+2} and D = det[u_0 u_1 u_2] this is w_i = (m . c_i) / (d_i D): the same
// weights as the paper's pseudocode (its s_i is D / (sin theta_{i+1} sin theta_{i-1})), but the
// sine of each dihedral angle comes from D instead of sqrt(1 - c^2), so the weights stay accurate
// when x approaches a face. The pseudocode's special cases are kept: x at a corner takes that
// corner's weight; x on a face (|D| ~ 0 and the half-perimeter h ~ pi) takes 2D barycentric
// weights sin(theta_i) d_{i+1} d_{i+2}; a face whose plane passes through x outside the face
// (|D| ~ 0, h ~ the longest side) contributes nothing. Each arc comes from a half chord,
// 2 asin(|a - b| / 2) or, past a right angle, pi - 2 asin(|a + b| / 2): accurate for every angle.
// Weights are normalised to sum to 1.
//
// Green coordinates (Lipman, Levin, Cohen-Or 2008). Green's third identity applied to the
// coordinate functions gives x = sum_i phi_i v_i + sum_j psi_j n_j with
//   phi_i = int over the faces around v_i of Gamma_i dG/dn,   psi_j = -int over face j of G,
// G = -1 / (4 pi |xi - x|) and Gamma_i the linear hat of v_i. On a face with outward normal n,
// signed height h = n . (a - x) and projection p of x, both integrals have closed forms (found with
// the divergence theorem in the face's plane, with m_e the outward in-plane normal of edge e,
// d_e = m_e . (e - x) and L_e = int_e ds / |xi - x| = log((r_a + r_b + l) / (r_a + r_b - l))):
//   int_t dG/dn Gamma_i = (Gamma_i(p) Omega - h grad Gamma_i . sum_e m_e L_e) / 4pi,
//   int_t -G = (sum_e d_e L_e - h Omega) / 4pi,
// Omega being the signed solid angle of the face (Van Oosterom and Strackee). These are the
// paper's coordinates; the edge-based form replaces its per-edge GCTriInt and its eps tests.
// Singular spots: a point on a face's interior takes the limit from inside the cage; a point on a
// cage vertex or edge (within 1e-8 of the edge, where rounding would blur the direction the
// coordinates depend on) follows the cage's surface by linear interpolation.
// A deformed cage moves x to sum_i phi_i v'_i + sum_j psi_j s_j n'_j, where s_j is the paper's
// stretch factor of face j from its rest and deformed edge vectors.
//
// Binding loops over points in parallel; each point's row is computed alone, so the result does
// not depend on the thread count. Deforming is one dot product per point and axis with the
// deformed vertices (and Green's scaled normals), stored as columns; points are again split
// between threads with a fixed per-point order of operations.
#include "core/coordinates.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "core/edge_table.h"
#include "core/errors.h"
#include "core/mesh_io.h"

namespace autocage {

namespace {

constexpr double kPi = 3.14159265358979323846;
// A point this close to a cage vertex (relative to the cage's diagonal) is that vertex.
constexpr double kVertexEps = 1e-12;
// |det[u0 u1 u2]| below this: x is in the face's plane. Skipping an outside face there costs
// O(eps) in the weights, while computing it costs O(1e-16 / eps): 1e-8 balances the two.
constexpr double kPlaneEps = 1e-8;
// Green: a point this close to a face's plane (relative to the cage's diagonal) is on it.
constexpr double kOnPlaneEps = 1e-13;
// Green: |u_a + u_b| below this means x is on edge (a, b) (within about 1e-8 of the edge's
// length). Green coordinates jump across a cage edge, so near one they hang on the direction from
// the edge to x, which rounding blurs: the error grows as 1e-19 / distance. Treating x as on the
// edge below 1e-8 keeps the error under about 1e-9 either way.
constexpr double kEdgeEps = 1e-8;

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are mapped as #x3 matrices");

// Cage connectivity shared by both coordinate types. Side i of a face is the edge opposite its
// corner i, from corner i+1 to corner i+2.
struct CageTopology {
  std::vector<std::array<int, 2>> edges;  // undirected, a < b
  std::vector<std::array<int, 3>> face_edge;
  std::vector<std::array<double, 3>> face_edge_sign;  // +1 if side i runs from edges[.][0] to [1]
  double diagonal = 0;
};

CageTopology cage_topology(const Mesh& cage) {
  if (cage.V.empty() || cage.F.empty()) throw InputError("cage", "the cage is empty");
  const int nv = static_cast<int>(cage.V.size());
  for (const Vec3& v : cage.V) {
    if (!v.allFinite()) throw InputError("cage", "a cage vertex is not finite");
  }
  CageTopology topo;
  topo.diagonal = bounding_box(cage.V).diagonal();
  for (size_t f = 0; f < cage.F.size(); ++f) {
    const Tri& t = cage.F[f];
    for (int i = 0; i < 3; ++i) {
      if (t[i] < 0 || t[i] >= nv) {
        throw InputError("cage", "face " + std::to_string(f) + " has vertex index " +
                                     std::to_string(t[i]) + " out of range");
      }
    }
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0] ||
        face_area(cage, static_cast<int>(f)) <= 1e-14 * topo.diagonal * topo.diagonal) {
      throw InputError("cage", "face " + std::to_string(f) + " is degenerate");
    }
  }
  // Every edge in two faces that run along it in opposite directions. The messages name the first
  // side (in face order) that repeats a direction of its edge, else the first lone directed edge.
  const EdgeTable edges = edge_table(cage);
  int repeated = INT_MAX;                        // a side, 3 f + k
  std::array<int, 2> lone = {INT_MAX, INT_MAX};  // a directed edge
  for (int e = 0; e < edges.size(); ++e) {
    bool seen[2] = {false, false};  // a use running a -> b, b -> a
    for (int i = edges.first[e]; i < edges.first[e + 1]; ++i) {
      const int u = edges.use[i];
      if (seen[EdgeTable::forward(u)]) {
        repeated = std::min(repeated, EdgeTable::side(u));
        break;
      }
      seen[EdgeTable::forward(u)] = true;
    }
    if (edges.uses(e) == 1) {
      const auto [a, b] = edges.edges[e];
      lone =
          std::min(lone, EdgeTable::forward(edges.use[edges.first[e]]) ? std::array<int, 2>{a, b}
                                                                       : std::array<int, 2>{b, a});
    }
  }
  if (repeated < INT_MAX) {
    const Tri& t = cage.F[repeated / 3];
    const int k = repeated % 3;
    throw InputError("cage", "edge (" + std::to_string(t[k]) + ", " +
                                 std::to_string(t[(k + 1) % 3]) +
                                 ") is used twice in the same direction: the cage is "
                                 "non-manifold or inconsistently oriented");
  }
  if (lone[0] < INT_MAX) {
    throw InputError("cage", "edge (" + std::to_string(lone[0]) + ", " + std::to_string(lone[1]) +
                                 ") has a single face: the cage is not closed");
  }
  topo.edges = edges.edges;
  const std::vector<int> side_edge = side_edges(edges, static_cast<int>(cage.F.size()));
  topo.face_edge.resize(cage.F.size());
  topo.face_edge_sign.resize(cage.F.size());
  for (size_t f = 0; f < cage.F.size(); ++f) {
    for (int i = 0; i < 3; ++i) {
      const int a = cage.F[f][(i + 1) % 3], b = cage.F[f][(i + 2) % 3];
      topo.face_edge[f][i] = side_edge[3 * f + (i + 1) % 3];
      topo.face_edge_sign[f][i] = a < b ? 1.0 : -1.0;
    }
  }
  return topo;
}

// Per-thread work arrays, sized once per thread.
struct Scratch {
  std::vector<Vec3> u;          // unit direction to each cage vertex
  std::vector<double> d;        // distance to each cage vertex
  std::vector<Vec3> cross;      // per edge: u_a x u_b
  std::vector<double> theta;    // per edge: arc between u_a and u_b
  std::vector<double> plus;     // per edge: |u_a + u_b|
  std::vector<double> log_len;  // per edge: L_e (Green)
};

// The angle between unit vectors a and b, accurate for every angle (the argument of asin stays
// below 1/sqrt(2), where asin is well conditioned); about twice as fast as atan2.
double arc_between(const Vec3& a, const Vec3& b) {
  return a.dot(b) >= 0 ? 2.0 * std::asin(0.5 * (a - b).norm())
                       : kPi - 2.0 * std::asin(0.5 * (a + b).norm());
}

// atan2(y, x) for x != 0 or y != 0, through atan (cheaper than atan2 here); y = +-0 with x < 0
// gives +pi.
double half_turn_atan2(double y, double x) {
  if (x > 0) return std::atan(y / x);
  if (x < 0) return std::atan(y / x) + (y >= 0 ? kPi : -kPi);
  return y > 0 ? 0.5 * kPi : (y < 0 ? -0.5 * kPi : 0.0);
}

// Mean value weights of x, written to w (#V, summing to 1).
void mean_value_row(const Vec3& x, const Mesh& cage, const CageTopology& topo, Scratch& s,
                    double* w) {
  const int nv = static_cast<int>(cage.V.size());
  std::fill(w, w + nv, 0.0);
  for (int j = 0; j < nv; ++j) {
    Vec3 r = cage.V[j] - x;
    s.d[j] = r.norm();
    if (s.d[j] <= kVertexEps * topo.diagonal) {
      w[j] = 1.0;
      return;
    }
    s.u[j] = r / s.d[j];
  }
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const Vec3& a = s.u[topo.edges[e][0]];
    const Vec3& b = s.u[topo.edges[e][1]];
    s.cross[e] = a.cross(b);
    s.theta[e] = arc_between(a, b);
  }
  double total = 0;
  for (size_t f = 0; f < cage.F.size(); ++f) {
    const Tri& t = cage.F[f];
    Vec3 c[3];
    double theta[3], sine[3];
    for (int i = 0; i < 3; ++i) {
      int e = topo.face_edge[f][i];
      c[i] = topo.face_edge_sign[f][i] * s.cross[e];  // u_{i+1} x u_{i+2}
      theta[i] = s.theta[e];
      sine[i] = s.cross[e].norm();
    }
    const double det = s.u[t[0]].dot(c[0]);
    if (std::abs(det) < kPlaneEps) {
      const double h = 0.5 * (theta[0] + theta[1] + theta[2]);
      const double longest = std::max({theta[0], theta[1], theta[2]});
      // On the face, or on one of its sides (the longest arc is then ~pi, and h ~ pi ~ the
      // longest arc leaves the next test to rounding): barycentric weights.
      if (kPi - longest < kPlaneEps || kPi - h <= h - longest) {
        std::fill(w, w + nv, 0.0);
        double sum = 0;
        for (int i = 0; i < 3; ++i) {
          double wi = sine[i] * s.d[t[(i + 1) % 3]] * s.d[t[(i + 2) % 3]];
          w[t[i]] += wi;
          sum += wi;
        }
        for (int i = 0; i < 3; ++i) w[t[i]] /= sum;
        return;
      }
      continue;  // in the face's plane, outside it: no contribution
    }
    // |det| <= sine[i] for every i, so the sines are at least kPlaneEps here.
    Vec3 m =
        0.5 * (theta[0] / sine[0] * c[0] + theta[1] / sine[1] * c[1] + theta[2] / sine[2] * c[2]);
    for (int i = 0; i < 3; ++i) {
      double wi = m.dot(c[i]) / (s.d[t[i]] * det);
      w[t[i]] += wi;
      total += wi;
    }
  }
  for (int j = 0; j < nv; ++j) w[j] /= total;
}

// Per-face data for Green coordinates, from the rest cage.
struct GreenFaces {
  std::vector<Vec3> normal;                      // unit, outward
  std::vector<std::array<Vec3, 3>> side_normal;  // side i's outward in-plane unit normal
  std::vector<std::array<double, 3>> altitude;   // distance from corner i to side i's line
  std::vector<double> edge_length;               // per topology edge
};

GreenFaces green_faces(const Mesh& cage, const CageTopology& topo) {
  GreenFaces g;
  const size_t nf = cage.F.size();
  g.normal.resize(nf);
  g.side_normal.resize(nf);
  g.altitude.resize(nf);
  for (size_t f = 0; f < nf; ++f) {
    const Tri& t = cage.F[f];
    g.normal[f] = face_normal(cage, static_cast<int>(f));
    for (int i = 0; i < 3; ++i) {
      const Vec3& a = cage.V[t[(i + 1) % 3]];
      const Vec3& b = cage.V[t[(i + 2) % 3]];
      Vec3 m = (b - a).cross(g.normal[f]).normalized();
      g.side_normal[f][i] = m;
      g.altitude[f][i] = m.dot(a - cage.V[t[i]]);
    }
  }
  for (const auto& e : topo.edges) g.edge_length.push_back((cage.V[e[1]] - cage.V[e[0]]).norm());
  return g;
}

// Green coordinates of x: phi (#V) and psi (#F).
void green_row(const Vec3& x, const Mesh& cage, const CageTopology& topo, const GreenFaces& g,
               Scratch& s, double* phi, double* psi) {
  const int nv = static_cast<int>(cage.V.size());
  const int nf = static_cast<int>(cage.F.size());
  std::fill(phi, phi + nv, 0.0);
  std::fill(psi, psi + nf, 0.0);
  // On the cage's vertices and edges the integrals are singular: a point there follows the cage's
  // surface (linear interpolation along the edge, no normal term). Such points only occur for a
  // model that touches its cage, which is not a valid cage.
  for (int j = 0; j < nv; ++j) {
    Vec3 r = cage.V[j] - x;
    s.d[j] = r.norm();
    if (s.d[j] <= kVertexEps * topo.diagonal) {
      phi[j] = 1.0;
      return;
    }
    s.u[j] = r / s.d[j];
  }
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const int a = topo.edges[e][0], b = topo.edges[e][1];
    s.plus[e] = (s.u[a] + s.u[b]).norm();
    if (s.plus[e] < kEdgeEps) {
      phi[a] = s.d[b] / (s.d[a] + s.d[b]);
      phi[b] = s.d[a] / (s.d[a] + s.d[b]);
      return;
    }
    s.log_len[e] = 2.0 * std::log((s.d[a] + s.d[b] + g.edge_length[e]) /
                                  (std::sqrt(s.d[a] * s.d[b]) * s.plus[e]));
  }
  constexpr double k4Pi = 4.0 * kPi;
  for (int f = 0; f < nf; ++f) {
    const Tri& t = cage.F[f];
    const Vec3& u0 = s.u[t[0]];
    const Vec3& u1 = s.u[t[1]];
    const Vec3& u2 = s.u[t[2]];
    // Solid angle: tan(Omega / 2) = det / (1 + u0.u1 + u1.u2 + u2.u0). Grouped around the side
    // with the smallest |u_a + u_b| (1 + u_a.u_b = |u_a + u_b|^2 / 2), the denominator has no
    // cancellation when x nears that side.
    const double det = u0.dot(u1.cross(u2));
    int k = 0;  // side with the smallest |u_{k+1} + u_{k+2}|
    for (int i = 1; i < 3; ++i) {
      if (s.plus[topo.face_edge[f][i]] < s.plus[topo.face_edge[f][k]]) k = i;
    }
    const Vec3& ua = s.u[t[(k + 1) % 3]];
    const Vec3& ub = s.u[t[(k + 2) % 3]];
    const double pk = s.plus[topo.face_edge[f][k]];
    const double denom = 0.5 * pk * pk + s.u[t[k]].dot(ua + ub);
    // On the face (in its plane, denom < 0), rounding picks the sign of det and so the side:
    // take the limit from inside the cage.
    const double h = g.normal[f].dot(cage.V[t[0]] - x);
    const double omega = (denom < 0 && std::abs(h) <= kOnPlaneEps * topo.diagonal)
                             ? 2.0 * kPi
                             : 2.0 * half_turn_atan2(det, denom);
    Vec3 sum_m_l = Vec3::Zero();
    double sum_d_l = 0;
    double dist[3];
    for (int i = 0; i < 3; ++i) {
      const Vec3& m = g.side_normal[f][i];
      const double l = s.log_len[topo.face_edge[f][i]];
      dist[i] = m.dot(cage.V[t[(i + 1) % 3]] - x);
      sum_m_l += l * m;
      sum_d_l += dist[i] * l;
    }
    psi[f] = (sum_d_l - h * omega) / k4Pi;
    for (int i = 0; i < 3; ++i) {
      phi[t[i]] +=
          (dist[i] * omega + h * g.side_normal[f][i].dot(sum_m_l)) / (k4Pi * g.altitude[f][i]);
    }
  }
}

using ColumnsX3 = Eigen::Matrix<double, Eigen::Dynamic, 3>;
using ConstPointsMap = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>;

// (w . x, w . y, w . z) over n entries, reading w once: the inner loop of deform_into. Four
// lanes per axis summed in a fixed order, so the result is the same on every run and thread count.
// Built for AVX2 only (about twice as fast as three Eigen dot products on SSE2); deform_into
// checks the CPU.
typedef double Lanes4 __attribute__((vector_size(32)));

__attribute__((target("avx2"))) Vec3 dot3_avx2(const double* w, const double* x, const double* y,
                                               const double* z, int n) {
  Lanes4 ax = {0, 0, 0, 0}, ay = ax, az = ax;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    Lanes4 wk, xk, yk, zk;
    std::memcpy(&wk, w + k, sizeof(wk));
    std::memcpy(&xk, x + k, sizeof(xk));
    std::memcpy(&yk, y + k, sizeof(yk));
    std::memcpy(&zk, z + k, sizeof(zk));
    ax += wk * xk;
    ay += wk * yk;
    az += wk * zk;
  }
  double sx = (ax[0] + ax[1]) + (ax[2] + ax[3]);
  double sy = (ay[0] + ay[1]) + (ay[2] + ay[3]);
  double sz = (az[0] + az[1]) + (az[2] + az[3]);
  for (; k < n; ++k) {
    sx += w[k] * x[k];
    sy += w[k] * y[k];
    sz += w[k] * z[k];
  }
  return Vec3(sx, sy, sz);
}

void require_same_vertex_count(const CageBinding& binding, size_t count) {
  if (count != binding.cage.V.size()) {
    throw OptionError("the deformed cage has " + std::to_string(count) +
                      " vertices but the cage the model was bound to has " +
                      std::to_string(binding.cage.V.size()));
  }
}

// --- binary format ---
constexpr char kMagic[8] = {'A', 'C', 'G', 'B', 'I', 'N', 'D', '\n'};
constexpr uint32_t kFormatVersion = 1;
// Sizes beyond these are not a binding this tool wrote (and would overflow size arithmetic).
constexpr uint64_t kMaxCount = uint64_t(1) << 31;

template <typename T>
void append_raw(std::string& out, const T* data, size_t count) {
  out.append(reinterpret_cast<const char*>(data), count * sizeof(T));
}

}  // namespace

const char* coordinate_type_name(CoordinateType type) {
  return type == CoordinateType::Green ? "green" : "mvc";
}

CageBinding bind_to_cage(const std::vector<Vec3>& points, const Mesh& cage, CoordinateType type) {
  const CageTopology topo = cage_topology(cage);
  for (const Vec3& p : points) {
    if (!p.allFinite()) throw OptionError("a point to bind to the cage is not finite");
  }
  const bool green = type == CoordinateType::Green;
  const GreenFaces gf = green ? green_faces(cage, topo) : GreenFaces{};
  const int nv = static_cast<int>(cage.V.size());
  const int nf = static_cast<int>(cage.F.size());
  const int np = static_cast<int>(points.size());

  CageBinding binding;
  binding.type = type;
  binding.cage = cage;
  binding.weights.resize(np, green ? nv + nf : nv);
#pragma omp parallel
  {
    Scratch s;
    s.u.resize(nv);
    s.d.resize(nv);
    s.cross.resize(topo.edges.size());
    s.theta.resize(topo.edges.size());
    s.plus.resize(topo.edges.size());
    s.log_len.resize(topo.edges.size());
#pragma omp for schedule(dynamic, 64)
    for (int p = 0; p < np; ++p) {
      double* row = binding.weights.row(p).data();
      if (green) {
        green_row(points[p], cage, topo, gf, s, row, row + nv);
      } else {
        mean_value_row(points[p], cage, topo, s, row);
      }
    }
  }
  return binding;
}

namespace {

// The paper's stretch factor of face f: sqrt(|u'|^2 |v|^2 - 2 (u'.v')(u.v) + |v'|^2 |u|^2) /
// (sqrt(8) area), with u, v the rest edges from corner 0 and u', v' the deformed ones.
double stretch_factor(const Mesh& rest, const std::vector<Vec3>& deformed, int f) {
  const Tri& t = rest.F[f];
  const Vec3 u = rest.V[t[1]] - rest.V[t[0]], v = rest.V[t[2]] - rest.V[t[0]];
  const Vec3 u2 = deformed[t[1]] - deformed[t[0]], v2 = deformed[t[2]] - deformed[t[0]];
  const double area = 0.5 * u.cross(v).norm();
  const double q = u2.squaredNorm() * v.squaredNorm() - 2.0 * u2.dot(v2) * u.dot(v) +
                   v2.squaredNorm() * u.squaredNorm();
  return std::sqrt(std::max(q, 0.0)) / (std::sqrt(8.0) * area);
}

}  // namespace

std::vector<double> green_stretch_factors(const Mesh& rest, const std::vector<Vec3>& deformed) {
  std::vector<double> s(rest.F.size());
  for (size_t f = 0; f < rest.F.size(); ++f)
    s[f] = stretch_factor(rest, deformed, static_cast<int>(f));
  return s;
}

void deform_into(const CageBinding& binding, const std::vector<Vec3>& cage_vertices,
                 std::vector<Vec3>& out) {
  require_same_vertex_count(binding, cage_vertices.size());
  const int nv = binding.num_cage_vertices();
  const int np = binding.num_points();
  const bool green = binding.type == CoordinateType::Green;
  const int ncols = static_cast<int>(binding.weights.cols());
  if (static_cast<int>(out.size()) != np) out.resize(np);
  if (np == 0) return;

  // The right-hand side as three contiguous columns: vertices, then scaled normals.
  // thread_local: the workers of the loop below must read the calling thread's copy.
  thread_local ColumnsX3 rhs_buffer;
  ColumnsX3& rhs = rhs_buffer;
  if (rhs.rows() != ncols) rhs.resize(ncols, 3);
  rhs.topRows(nv) = ConstPointsMap(cage_vertices.front().data(), nv, 3);
  if (green) {
    for (int f = 0; f < binding.num_cage_faces(); ++f) {
      const Tri& t = binding.cage.F[f];
      const Vec3 n = (cage_vertices[t[1]] - cage_vertices[t[0]])
                         .cross(cage_vertices[t[2]] - cage_vertices[t[0]]);
      const double len = n.norm();
      // A face collapsed to zero area has no normal; its term vanishes with its stretch.
      const Vec3 dir = len > 0 ? Vec3(n / len) : Vec3::Zero();
      rhs.row(nv + f) = stretch_factor(binding.cage, cage_vertices, f) * dir.transpose();
    }
  }
  const RowMatrixXd& w = binding.weights;
  const double *x = rhs.col(0).data(), *y = rhs.col(1).data(), *z = rhs.col(2).data();
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) {
#pragma omp parallel for schedule(static)
    for (int p = 0; p < np; ++p) out[p] = dot3_avx2(w.row(p).data(), x, y, z, ncols);
  } else {
#pragma omp parallel for schedule(static)
    for (int p = 0; p < np; ++p) {
      const auto row = w.row(p);
      out[p] = Vec3(row.dot(rhs.col(0).transpose()), row.dot(rhs.col(1).transpose()),
                    row.dot(rhs.col(2).transpose()));
    }
  }
}

std::vector<Vec3> deform(const CageBinding& binding, const Mesh& deformed_cage) {
  require_same_vertex_count(binding, deformed_cage.V.size());
  if (deformed_cage.F != binding.cage.F) {
    throw OptionError(
        "the deformed cage's faces differ from those of the cage the model was "
        "bound to (same face list, same order required)");
  }
  std::vector<Vec3> out;
  deform_into(binding, deformed_cage.V, out);
  return out;
}

void save_binding(const std::string& path, const CageBinding& binding) {
  const uint64_t np = binding.weights.rows(), nv = binding.cage.V.size(),
                 nf = binding.cage.F.size(), ncols = binding.weights.cols();
  std::string out;
  out.reserve(64 + nv * 24 + nf * 12 + np * ncols * 8);
  out.append(kMagic, sizeof(kMagic));
  const uint32_t header[2] = {kFormatVersion, binding.type == CoordinateType::Green ? 1u : 0u};
  append_raw(out, header, 2);
  const uint64_t sizes[4] = {np, nv, nf, ncols};
  append_raw(out, sizes, 4);
  for (const Vec3& v : binding.cage.V) append_raw(out, v.data(), 3);
  for (const Tri& t : binding.cage.F) {
    const int32_t idx[3] = {t[0], t[1], t[2]};
    append_raw(out, idx, 3);
  }
  append_raw(out, binding.weights.data(), np * ncols);
  write_file_atomic(path, out);
}

CageBinding load_binding(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) throw IoError(path, "cannot open for reading");
  const std::streamoff file_size = f.tellg();
  if (file_size < 0) throw IoError(path, "cannot read (not a regular file?)");
  std::string data(static_cast<size_t>(file_size), '\0');
  f.seekg(0);
  if (!f.read(data.data(), file_size)) throw IoError(path, "read failed");

  size_t pos = 0;
  auto read = [&](void* dst, size_t bytes, const char* what) {
    if (data.size() - pos < bytes) {
      throw InputError(path, std::string("truncated binding file (in the ") + what + ")");
    }
    std::memcpy(dst, data.data() + pos, bytes);
    pos += bytes;
  };
  if (data.size() < sizeof(kMagic) || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0) {
    throw InputError(path, "not an autocage binding file");
  }
  pos = sizeof(kMagic);
  uint32_t header[2];
  read(header, sizeof(header), "header");
  if (header[0] != kFormatVersion) {
    throw InputError(path, "binding format version " + std::to_string(header[0]) +
                               " is not supported (this build reads version " +
                               std::to_string(kFormatVersion) + ")");
  }
  if (header[1] > 1) throw InputError(path, "unknown coordinate type " + std::to_string(header[1]));
  uint64_t sizes[4];
  read(sizes, sizeof(sizes), "header");
  const uint64_t np = sizes[0], nv = sizes[1], nf = sizes[2], ncols = sizes[3];
  CageBinding binding;
  binding.type = header[1] == 1 ? CoordinateType::Green : CoordinateType::MeanValue;
  const uint64_t expected_cols = binding.type == CoordinateType::Green ? nv + nf : nv;
  if (np >= kMaxCount || nv >= kMaxCount || nf >= kMaxCount || ncols != expected_cols) {
    throw InputError(path, "inconsistent sizes in the header");
  }
  const uint64_t expected = pos + nv * 24 + nf * 12 + np * ncols * 8;
  if (data.size() < expected) {
    throw InputError(path, "truncated binding file (" + std::to_string(data.size()) + " bytes, " +
                               std::to_string(expected) + " expected)");
  }
  if (data.size() > expected) throw InputError(path, "trailing bytes after the weights");
  binding.cage.V.resize(nv);
  for (Vec3& v : binding.cage.V) read(v.data(), 24, "cage");
  binding.cage.F.resize(nf);
  for (Tri& t : binding.cage.F) {
    int32_t idx[3];
    read(idx, sizeof(idx), "cage");
    t = {idx[0], idx[1], idx[2]};
  }
  try {
    cage_topology(binding.cage);
  } catch (const InputError& e) {
    throw InputError(path, std::string("bad stored cage: ") + e.what());
  }
  binding.weights.resize(static_cast<Eigen::Index>(np), static_cast<Eigen::Index>(ncols));
  read(binding.weights.data(), np * ncols * 8, "weights");
  if (!binding.weights.allFinite()) throw InputError(path, "non-finite weights");
  return binding;
}

}  // namespace autocage
