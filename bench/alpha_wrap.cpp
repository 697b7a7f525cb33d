// A reference cage for the benchmarks: CGAL's 3D alpha wrapping (Portaneri et al., "Alpha
// Wrapping with an Offset", 2022) run on a model read and written by autocage's own loader and
// writer, so bench/quality.py and bench/scaling.py can measure both methods with the same checker
// on the same input. Built only when CGAL is found; autocage itself never depends on it.
//
// usage: autocage_alpha_wrap MODEL OUT.off [--alpha-ratio 10] [--offset-ratio 60]
// alpha = bounding-box diagonal / alpha-ratio, offset = diagonal / offset-ratio. Prints the wrap's
// face count and the seconds alpha_wrap_3 took (CGAL runs it on one thread).

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/errors.h"
#include "core/mesh.h"
#include "core/mesh_io.h"
#include "core/options.h"

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Wrap = CGAL::Surface_mesh<Point>;

constexpr const char* kUsage =
    "usage: autocage_alpha_wrap MODEL OUT.off [--alpha-ratio 10] [--offset-ratio 60]\n"
    "  alpha = bounding-box diagonal / alpha-ratio, offset = diagonal / offset-ratio\n";

struct WrapOptions {
  double alpha_ratio = 10;   // alpha = diagonal / alpha_ratio: the smallest gap the wrap enters
  double offset_ratio = 60;  // offset = diagonal / offset_ratio: how far the wrap stays outside
};

autocage::Mesh mesh_from_wrap(const Wrap& wrap) {
  autocage::Mesh mesh;
  // The wrap comes out fresh, but Surface_mesh indices may have gaps after removals: renumber.
  std::unordered_map<Wrap::Vertex_index, int> index;
  for (Wrap::Vertex_index v : wrap.vertices()) {
    const Point& p = wrap.point(v);
    index.emplace(v, static_cast<int>(mesh.V.size()));
    mesh.V.emplace_back(p.x(), p.y(), p.z());
  }
  for (Wrap::Face_index f : wrap.faces()) {
    autocage::Tri t{};
    int k = 0;
    for (Wrap::Vertex_index v : wrap.vertices_around_face(wrap.halfedge(f))) {
      if (k == 3) throw autocage::Error("alpha_wrap_3 returned a face that is not a triangle");
      t[k++] = index.at(v);
    }
    if (k != 3) throw autocage::Error("alpha_wrap_3 returned a face that is not a triangle");
    mesh.F.push_back(t);
  }
  return mesh;
}

autocage::Mesh wrap_mesh(const autocage::Mesh& model, const WrapOptions& options, double* seconds) {
  std::vector<Point> points;
  points.reserve(model.V.size());
  for (const autocage::Vec3& p : model.V) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(model.F.size());
  for (const autocage::Tri& t : model.F)
    faces.push_back({std::size_t(t[0]), std::size_t(t[1]), std::size_t(t[2])});

  const double diagonal = autocage::bounding_box(model.V).diagonal();
  const auto start = std::chrono::steady_clock::now();
  Wrap wrap;
  CGAL::alpha_wrap_3(points, faces, diagonal / options.alpha_ratio, diagonal / options.offset_ratio,
                     wrap);
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return mesh_from_wrap(wrap);
}

int run(int argc, char** argv) {
  std::vector<std::string> positional;
  WrapOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg == "--alpha-ratio" || arg == "--offset-ratio") {
      if (i + 1 == argc) throw autocage::OptionError(arg + ": needs a value");
      const double value = autocage::parse_number(arg, argv[++i], 1e-3, 1e6);
      (arg == "--alpha-ratio" ? options.alpha_ratio : options.offset_ratio) = value;
    } else if (!arg.empty() && arg[0] == '-') {
      throw autocage::OptionError("unknown option '" + arg + "'");
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const autocage::Mesh model = autocage::read_mesh(positional[0]);
  double seconds = 0;
  const autocage::Mesh wrap = wrap_mesh(model, options, &seconds);
  if (wrap.empty()) throw autocage::Error(positional[0] + ": alpha_wrap_3 returned an empty wrap");
  autocage::write_mesh(positional[1], wrap);
  std::printf("faces %zu\nseconds %.4f\n", wrap.F.size(), seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const autocage::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const autocage::OptionError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
