// Meshes and states built in code for the renderer tests, and image comparisons.
#pragma once

#include <string>

#include "core/mesh.h"
#include "core/pipeline.h"
#include "render/renderer.h"

namespace autocage::render::test {

/// An axis-aligned box [lo, hi], 8 vertices, 12 triangles, outward.
Mesh box_mesh(const Vec3& lo, const Vec3& hi);
/// A UV sphere, outward: `stacks` rings between the poles, `slices` around.
Mesh sphere_mesh(const Vec3& center, double radius, int stacks = 24, int slices = 48);

/// A state with every stage product made by hand around `model`: the bv is its box, the tree
/// two levels of halved boxes, the shell, hull and net boxes grown by 5 %, 10 % and 15 %, the cage
/// a sphere.
PipelineState hand_built_state(const Mesh& model);

/// Fraction of pixels that differ from `background` (0-1 floats) by more than 2 in a channel.
double coverage(const Image& image, const glm::vec3& background);

/// Mean absolute channel difference (0-255) and fraction of pixels off by more than 32 in some
/// channel; images must have the same size (else both are 255 and 1).
struct ImageDiff {
  double mean = 0;
  double off = 0;
};
ImageDiff compare_images(const Image& a, const Image& b);

/// Runs `autocage render ARGS` (ARGS quoted for the shell) with no DISPLAY; returns its exit code
/// and leaves its stderr in *err (by way of a file named after the running test: ctest runs the
/// tests side by side).
int run_render_cli(const std::string& args, std::string* err);

/// Compares `image` with tests/render/golden/NAME.png, or rewrites that file when the environment
/// has AUTOCAGE_UPDATE_GOLDEN=1. Fails the calling test with the measured difference.
void expect_matches_golden(const Image& image, const std::string& name);

}  // namespace autocage::render::test
