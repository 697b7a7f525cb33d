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

/// Writes `contents` to `path` atomically (temporary file in the same folder, then rename).
void write_file_atomic(const std::string& path, const std::string& contents);

}  // namespace autocage
