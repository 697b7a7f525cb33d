// glTF 2.0, through tinygltf: .gltf (JSON, buffers in external files or data URIs) and .glb.
#pragma once

#include <string>
#include <string_view>

#include "core/mesh.h"

namespace autocage {

enum class GltfContainer { Json, Binary };

/// The triangles of every mesh that the default scene (scene 0 if none is set) places, each
/// node's transform (matrix or translation, rotation, scale) composed down the hierarchy and
/// applied in double precision. Primitives of mode TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN
/// are read, indexed or not; points and lines are skipped. Each primitive placed by a node brings
/// its own vertices, in accessor order: nothing is merged, so a mesh placed twice is two pieces.
/// A node whose transform mirrors (negative determinant) has its triangles turned back to
/// counter-clockwise. External buffers are read from `folder`, or refused if it is empty (data
/// in memory). InputError naming `name` for anything out of range, non-finite or missing.
Mesh parse_gltf(std::string_view data, GltfContainer container, const std::string& name,
                const std::string& folder);

/// The mesh as one indexed TRIANGLES primitive: positions as floats (the nearest float to each
/// coordinate), indices as unsigned ints, in a data URI (Json) or the BIN chunk (Binary). Error
/// if the mesh is empty or a coordinate is beyond float's range.
std::string format_gltf(const Mesh& mesh, GltfContainer container);

}  // namespace autocage
