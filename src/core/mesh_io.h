// Reading and writing meshes. Readers keep the file's vertex order and triangulate polygons;
// every problem raises InputError naming the file (and the line where there is one).
#pragma once

#include <string>

#include "core/mesh.h"

namespace autocage {

/// Reads OBJ, OFF (also COFF, NOFF, comments), STL (binary and ASCII), PLY (ASCII and binary),
/// glTF (.gltf, its external buffers beside it, or .glb) by extension (case-insensitive). Rejects
/// empty meshes, non-finite coordinates and bad indices.
Mesh read_mesh(const std::string& path);

/// Parses a mesh from memory; `name` is used in messages and `format` is "obj", "off", "stl",
/// "ply", "gltf" (external buffers refused: there is no folder) or "glb".
Mesh parse_mesh(const std::string& data, const std::string& format, const std::string& name);

/// Writes OBJ, OFF, PLY (binary little-endian), glTF (.gltf with its buffer in a data URI) or GLB
/// by extension, through a temporary file in the same folder renamed on success: an existing
/// file is left untouched on any failure. Raises IoError or OptionError.
void write_mesh(const std::string& path, const Mesh& mesh);

/// The bytes write_mesh would write, for `format` "obj", "off", "ply", "gltf" or "glb"
/// (OptionError otherwise): shortest round-trip coordinates in text and doubles in PLY, so that
/// parse_mesh(format_mesh(m, f), f, name) gives back m exactly; glTF holds floats, and gives back
/// the nearest float to each coordinate. Raises Error if a coordinate is not finite (or, for
/// glTF, beyond float's range) or an index is out of range.
std::string format_mesh(const Mesh& mesh, const std::string& format);

/// Whether write_mesh writes `path`'s extension (case-insensitive).
bool writes_mesh_extension(const std::string& path);
/// The extensions write_mesh writes, for messages: ".obj, .off, .ply, .gltf, .glb".
std::string written_mesh_extensions();

/// Writes `contents` to `path` atomically (temporary file in the same folder, then rename).
void write_file_atomic(const std::string& path, const std::string& contents);

}  // namespace autocage
