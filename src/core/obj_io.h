// Wavefront OBJ: 'v' and 'f' lines (faces of any size, absolute or relative indices, texture
// and normal indices checked and dropped); every other line is skipped.
#pragma once

#include <string>
#include <string_view>

#include "core/mesh.h"

namespace autocage {

/// The mesh of an OBJ text, vertices in file order; InputError naming `name` and the line.
Mesh parse_obj(std::string_view text, const std::string& name);

/// 'v' and 'f' lines, coordinates in their shortest round-trip form.
std::string format_obj(const Mesh& mesh);

}  // namespace autocage
