// Shared body of the mesh fuzz targets: parsing arbitrary bytes must either raise an
// autocage::Error or give a mesh every later stage can trust and that writes and reads back
// unchanged. Anything else aborts, and libFuzzer keeps the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/errors.h"
#include "core/mesh_io.h"

namespace autocage {

inline void fuzz_parse_mesh(const uint8_t* data, size_t size, const char* format) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  Mesh mesh;
  try {
    mesh = parse_mesh(bytes, format, std::string("fuzz.") + format);
  } catch (const Error& e) {
    const std::string what = e.what();
    // Messages are one line that names the file.
    if (what.find('\n') != std::string::npos) std::abort();
    if (what.find("fuzz.") == std::string::npos) std::abort();
    // tinyobjloader only sees lines that passed our checks; if it still fails or disagrees, the
    // checks missed something.
    if (what.find("OBJ parser") != std::string::npos) std::abort();
    return;
  }
  if (mesh.F.empty()) std::abort();
  const int nv = static_cast<int>(mesh.V.size());
  for (const Vec3& p : mesh.V) {
    if (!p.allFinite()) std::abort();
  }
  bool has_area = false;
  for (int f = 0; f < static_cast<int>(mesh.F.size()); ++f) {
    for (int v : mesh.F[f]) {
      if (v < 0 || v >= nv) std::abort();
    }
    has_area = has_area || face_area(mesh, f) > 0;
  }
  if (!has_area) std::abort();

  // Whatever was read must survive being written and read back, bit for bit.
  for (const char* out : {"obj", "off"}) {
    const Mesh back = parse_mesh(format_mesh(mesh, out), out, "round-trip");
    if (back.V.size() != mesh.V.size() || back.F != mesh.F) std::abort();
    for (size_t i = 0; i < mesh.V.size(); ++i) {
      if (back.V[i] != mesh.V[i]) std::abort();
    }
  }
}

}  // namespace autocage
