// What the units of the cage check (check.h, docs/cage-quality.md) share: the model's points that
// checks 6 and 7 and the distance model->cage go through, and the grain of their parallel work.
// Not part of the check's interface: the units' declarations live in namespace cage_check.
#pragma once

#include <limits>
#include <vector>

#include "core/mesh.h"

namespace autocage::cage_check {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Loops over fewer point queries than this stay on one thread: starting threads costs more.
constexpr int kParallelMin = 4096;
// Groups of this many model points or fewer are measured point by point.
constexpr int kGroupMin = 8;
// Groups of model points larger than this are split in parallel tasks.
constexpr int kTaskMin = 8192;

// A model point: the model's vertices are points 0 .. #V-1, the surface samples follow.
struct ModelPoint {
  Vec3 p;
  int index;  // into the caller's arrays
};

inline ModelPoint model_point(const Mesh& model, const std::vector<Vec3>& samples, int i) {
  const int nv = static_cast<int>(model.V.size());
  return {i < nv ? model.V[i] : samples[i - nv], i};
}

inline std::vector<ModelPoint> model_points(const Mesh& model, const std::vector<Vec3>& samples) {
  std::vector<ModelPoint> points(model.V.size() + samples.size());
  for (size_t i = 0; i < points.size(); ++i) {
    points[i] = model_point(model, samples, static_cast<int>(i));
  }
  return points;
}

}  // namespace autocage::cage_check
