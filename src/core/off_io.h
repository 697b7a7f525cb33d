// Object File Format: OFF and its variants (COFF, NOFF, STOFF...), comments, faces of any size.
#pragma once

#include <string>
#include <string_view>

#include "core/mesh.h"

namespace autocage {

/// The mesh of an OFF text; InputError naming `name` and the line.
Mesh parse_off(std::string_view text, const std::string& name);

/// "OFF", the counts, then vertex and face lines, coordinates in their shortest round-trip form.
std::string format_off(const Mesh& mesh);

}  // namespace autocage
