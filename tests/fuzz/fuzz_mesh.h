// Shared body of the mesh fuzz targets: parsing arbitrary bytes must either raise an
// autocage::Error or give a mesh every later stage can trust and that writes and reads back
// unchanged in every format written. Anything else aborts, and libFuzzer keeps the input.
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
    // tinyobjloader only reads files that passed our checks; if it still fails or disagrees, the
    // checks missed something. (The file's own words may be quoted later in a message.)
    if (what.rfind("fuzz.obj: OBJ parser", 0) == 0) std::abort();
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

  // Whatever was read must survive being written and read back, bit for bit where the format
  // holds doubles,
  for (const char* out : {"obj", "off", "ply"}) {
    const Mesh back = parse_mesh(format_mesh(mesh, out), out, "round-trip");
    if (back.V.size() != mesh.V.size() || back.F != mesh.F) std::abort();
    for (size_t i = 0; i < mesh.V.size(); ++i) {
      if (back.V[i] != mesh.V[i]) std::abort();
    }
  }
  // and as the nearest floats in glTF, unless a coordinate is beyond float's range.
  for (const char* out : {"gltf", "glb"}) {
    std::string bytes;
    try {
      bytes = format_mesh(mesh, out);
    } catch (const Error&) {
      continue;
    }
    Mesh back;
    try {
      back = parse_mesh(bytes, out, "round-trip");
    } catch (const InputError& e) {
      // Rounding to floats may leave no face with area, as when coordinates underflow.
      if (std::string(e.what()).find("degenerate") == std::string::npos) std::abort();
      continue;
    }
    if (back.V.size() != mesh.V.size() || back.F != mesh.F) std::abort();
    for (size_t i = 0; i < mesh.V.size(); ++i) {
      if (back.V[i] != mesh.V[i].cast<float>().cast<double>()) std::abort();
    }
  }
}

}  // namespace autocage
