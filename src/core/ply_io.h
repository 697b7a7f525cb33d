// Stanford PLY: ASCII, binary little-endian and binary big-endian.
#pragma once

#include <string>
#include <string_view>

#include "core/mesh.h"

namespace autocage {

enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

/// The mesh of PLY bytes: the x, y, z properties of the 'vertex' element (of any numeric type) and
/// the 'vertex_indices' (or 'vertex_index') list of the 'face' element (counts and indices of any
/// integer type); every other property and element is skipped. Polygons are cut into a fan around
/// their first corner, as OFF's are. InputError naming `name` (and the line, in the header and in
/// ASCII data) for anything that is not a well-formed PLY of a mesh, header counts the file's size
/// cannot hold included, before anything is sized by them.
Mesh parse_ply(std::string_view data, const std::string& name);

/// A PLY of the mesh: vertices as double x, y, z, so that parse_ply gives them back exactly, and
/// faces as 'vertex_indices' lists of int with a uchar count.
std::string format_ply(const Mesh& mesh, PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);

}  // namespace autocage
