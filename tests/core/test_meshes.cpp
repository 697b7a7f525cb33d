// Builders for the test meshes: quads are split into two triangles, caps are fans around a pole.
#include "test_meshes.h"

#include <cassert>
#include <cmath>

#include "core/mesh_io.h"

namespace autocage {
namespace test {
namespace {

// Quad a, b, c, d counter-clockwise seen from outside.
void add_quad(Mesh& m, int a, int b, int c, int d) {
  m.F.push_back({a, b, c});
  m.F.push_back({a, c, d});
}

}  // namespace

Mesh make_box(const Vec3& min, const Vec3& max) {
  Mesh m;
  // Bit k of the index picks max along axis k, as Box::corners does.
  for (int i = 0; i < 8; ++i) {
    m.V.emplace_back((i & 1) ? max.x() : min.x(), (i & 2) ? max.y() : min.y(),
                     (i & 4) ? max.z() : min.z());
  }
  add_quad(m, 0, 2, 3, 1);  // z = min
  add_quad(m, 4, 5, 7, 6);  // z = max
  add_quad(m, 0, 1, 5, 4);  // y = min
  add_quad(m, 2, 6, 7, 3);  // y = max
  add_quad(m, 0, 4, 6, 2);  // x = min
  add_quad(m, 1, 3, 7, 5);  // x = max
  return m;
}

Mesh make_uv_sphere(const Vec3& center, double r, int n) {
  assert(n >= 3);
  const int meridians = 2 * n;
  Mesh m;
  m.V.push_back(center + Vec3(0, 0, r));  // north pole
  for (int i = 1; i <= n; ++i) {
    double theta = M_PI * i / (n + 1);
    for (int j = 0; j < meridians; ++j) {
      double phi = 2 * M_PI * j / meridians;
      m.V.push_back(center + r * Vec3(std::sin(theta) * std::cos(phi),
                                      std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  }
  m.V.push_back(center + Vec3(0, 0, -r));  // south pole
  const int south = static_cast<int>(m.V.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * meridians + (j % meridians); };
  for (int j = 0; j < meridians; ++j) m.F.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i < n; ++i) {
    for (int j = 0; j < meridians; ++j) {
      add_quad(m, ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
  for (int j = 0; j < meridians; ++j) m.F.push_back({south, ring(n, j + 1), ring(n, j)});
  return m;
}

Mesh make_octahedron_sphere(int levels, double r, const Vec3& center) {
  Mesh m;
  m.V = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
         Vec3(0, -1, 0), Vec3(0, 0, 1),  Vec3(0, 0, -1)};
  m.F = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int i = 0; i < levels; ++i) m = subdivide_midpoint(m);
  for (Vec3& v : m.V) v = center + r * v.normalized();
  return m;
}

Mesh make_ball_lattice(int n, double spacing) {
  Mesh balls;
  for (int i = 0; i < n * n * n; ++i) {
    const Mesh b = make_uv_sphere(spacing * Vec3(i % n, i / n % n, i / (n * n)), 1.0, 12);
    const int base = static_cast<int>(balls.V.size());
    balls.V.insert(balls.V.end(), b.V.begin(), b.V.end());
    for (Tri t : b.F) balls.F.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return balls;
}

Mesh make_torus(double R, double r, int n, int m) {
  assert(n >= 3 && m >= 3);
  Mesh t;
  for (int i = 0; i < n; ++i) {
    double u = 2 * M_PI * i / n;
    for (int j = 0; j < m; ++j) {
      double v = 2 * M_PI * j / m;
      double rho = R + r * std::cos(v);
      t.V.emplace_back(rho * std::cos(u), rho * std::sin(u), r * std::sin(v));
    }
  }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) add_quad(t, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  }
  return t;
}

Mesh make_torus_knot(int p, int q, double r, int n, int m) {
  assert(n >= 3 && m >= 3);
  auto knot = [&](double t) {
    return Vec3((2 + std::cos(q * t)) * std::cos(p * t), (2 + std::cos(q * t)) * std::sin(p * t),
                std::sin(q * t));
  };
  Mesh k;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    const Vec3 along = (knot(t + 1e-4) - knot(t - 1e-4)).normalized();
    Vec3 a = along.cross(Vec3(0, 0, 1));
    if (a.norm() < 1e-6) a = along.cross(Vec3(1, 0, 0));
    a.normalize();
    const Vec3 b = a.cross(along);  // (a, b) turns so that the quads face outward
    for (int j = 0; j < m; ++j) {
      const double s = 2 * M_PI * j / m;
      k.V.push_back(knot(t) + r * (std::cos(s) * a + std::sin(s) * b));
    }
  }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) add_quad(k, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  }
  return k;
}

Mesh make_l_shape() {
  // The L's outline in the xy plane, counter-clockwise, extruded from z = 0 to z = 1.
  const double outline[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  Mesh m;
  for (int z = 0; z < 2; ++z) {
    for (const auto& p : outline) m.V.emplace_back(p[0], p[1], z);
  }
  for (int i = 0; i < 6; ++i) {
    int j = (i + 1) % 6;
    add_quad(m, i, j, j + 6, i + 6);
  }
  // Caps: the L is split into the quads 0-1-2-3 and 0-3-4-5 (both convex).
  add_quad(m, 0, 3, 2, 1);  // bottom, seen from below
  add_quad(m, 0, 5, 4, 3);
  add_quad(m, 6, 7, 8, 9);  // top
  add_quad(m, 6, 9, 10, 11);
  return m;
}

Mesh transformed(const Mesh& mesh, const Mat3& rotation, const Vec3& offset) {
  Mesh out = mesh;
  for (Vec3& p : out.V) p = rotation * p + offset;
  return out;
}

const std::vector<std::string>& asset_names() {
  static const std::vector<std::string> names = {"bunny.obj",   "cow.off",  "elephant.off",
                                                 "fandisk.off", "hand.off", "knot.off",
                                                 "mushroom.off"};
  return names;
}

Mesh read_asset(const std::string& name) {
  return read_mesh(std::string(AUTOCAGE_ASSETS) + "/" + name);
}

}  // namespace test
}  // namespace autocage
