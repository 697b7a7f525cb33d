// Small closed meshes built in code, shared by the core tests. All are closed, 2-manifold and
// oriented counter-clockwise seen from outside (positive signed volume).
#pragma once

#include <string>
#include <vector>

#include "core/mesh.h"

namespace autocage {
namespace test {

/// Axis-aligned box [min, max]: 8 vertices, 12 triangles.
Mesh make_box(const Vec3& min, const Vec3& max);

/// UV sphere of radius r: n >= 3 rings of latitude between the poles (n + 1 bands) and 2n
/// meridians; poles are single vertices.
Mesh make_uv_sphere(const Vec3& center, double r, int n);

/// A sphere of radius r about `center`: an octahedron subdivided `levels` times, its vertices
/// then pushed onto the sphere (level 0: the octahedron itself).
Mesh make_octahedron_sphere(int levels, double r = 1, const Vec3& center = Vec3::Zero());

/// n x n x n separate unit balls (uv spheres of resolution 12), their centres `spacing` apart.
Mesh make_ball_lattice(int n, double spacing);

/// Torus around the z axis: tube centre radius R, tube radius r, n >= 3 segments around z, m >= 3
/// around the tube.
Mesh make_torus(double R, double r, int n, int m);

/// A tube of radius r around the (p, q) torus knot ((2 + cos qt) cos pt, (2 + cos qt) sin pt,
/// sin qt): n >= 3 segments along the knot, m >= 3 around the tube (r below the knot's reach).
Mesh make_torus_knot(int p, int q, double r, int n, int m);

/// An L-shaped prism: the union of [0,2]x[0,1]x[0,1] and [0,1]x[1,2]x[0,1] (volume 3), not convex.
Mesh make_l_shape();

/// The mesh rotated by `rotation` about the origin, then translated by `offset`.
Mesh transformed(const Mesh& mesh, const Mat3& rotation, const Vec3& offset = Vec3::Zero());

/// The models in assets/ (bunny.obj, cow.off, ...), and one read from there by file name.
const std::vector<std::string>& asset_names();
Mesh read_asset(const std::string& name);

}  // namespace test
}  // namespace autocage
