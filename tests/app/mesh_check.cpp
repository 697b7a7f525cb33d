// mesh_check same|moved A B: exits 1 unless A and B read as meshes with the same vertex and face
// counts and the same faces, and then (same) every vertex of B is within 1e-6 of A's bounding-box
// diagonal of A's, or (moved) some vertex is farther than that. Used by the deform window test.
#include <cstdio>
#include <exception>
#include <string>

#include "core/mesh.h"
#include "core/mesh_io.h"

int main(int argc, char** argv) {
  const std::string mode = argc == 4 ? argv[1] : "";
  if (mode != "same" && mode != "moved") {
    std::fprintf(stderr, "usage: mesh_check same|moved A B\n");
    return 2;
  }
  try {
    const autocage::Mesh a = autocage::read_mesh(argv[2]);
    const autocage::Mesh b = autocage::read_mesh(argv[3]);
    std::printf("%s: %zu vertices, %zu faces; %s: %zu vertices, %zu faces\n", argv[2], a.V.size(),
                a.F.size(), argv[3], b.V.size(), b.F.size());
    if (a.V.size() != b.V.size() || a.F.size() != b.F.size() || a.F != b.F) {
      std::printf("different vertex counts, face counts or faces\n");
      return 1;
    }
    const double tolerance = 1e-6 * autocage::bounding_box(a.V).diagonal();
    double largest = 0;
    for (size_t i = 0; i < a.V.size(); ++i) largest = std::max(largest, (a.V[i] - b.V[i]).norm());
    std::printf("largest vertex distance %.3g (tolerance %.3g)\n", largest, tolerance);
    return (mode == "same") == (largest <= tolerance) ? 0 : 1;
  } catch (const std::exception& e) {
    std::printf("error: %s\n", e.what());
    return 1;
  }
}
