// Reading and writing meshes. Readers keep the file's vertex order and triangulate polygons;
// every problem raises InputError naming the file (and the line where there is one).
#pragma once

#include <string>

#include "core/mesh.h"

namespace autocage {

/// Reads OBJ (tinyobjloader), OFF (also COFF, NOFF, comments) or STL (binary and ASCII), by
/// extension (case-insensitive). Rejects empty meshes, non-finite coordinates and bad indices.
Mesh read_mesh(const std::string& path);

/// Parses a mesh from memory; `name` is used in messages and `format` is "obj", "off" or "stl".
Mesh parse_mesh(const std::string& data, const std::string& format, const std::string& name);

/// Writes OBJ or OFF by extension, through a temporary file in the same folder renamed on
/// success: an existing file is left untouched on any failure. Raises IoError or OptionError.
void write_mesh(const std::string& path, const Mesh& mesh);

/// The text write_mesh would write, for `format` "obj" or "off" (OptionError otherwise): shortest
/// round-trip coordinates, so parse_mesh(format_mesh(m, f), f, name) gives back m exactly. Raises
/// Error if a coordinate is not finite or an index is out of range.
std::string format_mesh(const Mesh& mesh, const std::string& format);

/// Writes `contents` to `path` atomically (temporary file in the same folder, then rename).
void write_file_atomic(const std::string& path, const std::string& contents);

}  // namespace autocage
