#include "contract_runs.h"

#include "core/geometry.h"
#include "test_meshes.h"

namespace autocage {
namespace test {

std::vector<std::pair<Mesh, ContractOptions>> contract_runs() {
  ContractOptions strict;
  strict.step = kRunClearance;
  strict.min_step = 0.0025;
  strict.patience = 3;
  std::vector<std::pair<Mesh, ContractOptions>> runs;
  runs.emplace_back(make_torus(1.0, 0.35, 24, 12), strict);
  ContractOptions plain = strict;
  plain.attraction = 0;
  runs.emplace_back(make_l_shape(), plain);
  ContractOptions paper = strict;
  paper.collision = Collision::Paper;
  runs.emplace_back(make_uv_sphere(Vec3::Zero(), 1.0, 12), paper);
  return runs;
}

Mesh net_around(const Mesh& model) {
  const Aabb box = bounding_box(model.V);
  return make_octahedron_sphere(3, 0.6 * box.diagonal(), box.center());
}

}  // namespace test
}  // namespace autocage
