// STL, binary and ASCII (told apart by the binary size rule). STL has no indices: identical
// positions are merged in order of first appearance.
#pragma once

#include <string>
#include <string_view>

#include "core/mesh.h"

namespace autocage {

/// The mesh of STL bytes; InputError naming `name` (and the line, for ASCII).
Mesh parse_stl(std::string_view data, const std::string& name);

}  // namespace autocage
