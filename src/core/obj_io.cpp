// Wavefront OBJ reader and writer.
//
// The reader is a strict pass over untrusted text that refuses, with the file name and the line,
// anything a later stage could trip on (non-finite coordinates, indices out of range, faces with
// fewer than three corners, meshes with no area). It reads the file in one forward pass: the
// plain 'v' and 'f' lines, nearly all of a real file, are parsed where they stand (text_scan.h's
// fast path), and any other line is read again by the token-splitting code that owns the error
// messages. Positions come from std::from_chars, correctly rounded.
// tinyobjloader is permissive (it reads "nan" or "abc" as 0, skips faces with bad indices) and its
// number parser is not correctly rounded (about half of the %.17g values written by format_obj
// come back one ulp off), so each 'v' and 'f' line is validated by us. A triangle 'f' line is
// taken as it stands (tinyobjloader would pass it on unchanged); tinyobjloader triangulates the
// faces of more than 3 corners, and sees only those (see triangulate_polygons).
#include "core/obj_io.h"

#include <tiny_obj_loader.h>

#include <cassert>
#include <vector>

#include "core/errors.h"
#include "core/io_common.h"
#include "core/text_scan.h"

namespace autocage {

using namespace text;

namespace {

// Resolves one OBJ index (1-based, or negative relative to the `count` elements read so far).
long resolve_obj_index(std::string_view token, long count, const char* what,
                       const std::string& name, long line) {
  long i = 0;
  if (!parse_integer(token, i))
    throw InputError(name, std::string(what) + " index " + quote(token) + " is not an integer",
                     line);
  if (i == 0) throw InputError(name, std::string(what) + " index 0 (OBJ counts from 1)", line);
  long resolved = i > 0 ? i - 1 : count + i;
  if (resolved < 0 || resolved >= count)
    throw InputError(name,
                     std::string(what) + " index " + quote(token) + " out of range (" +
                         std::to_string(count) + " defined so far)",
                     line);
  return resolved;
}

// Texture and normal indices are not used, but tinyobjloader fails on a zero and misreads one
// beyond int, so they are checked for that much.
void check_attribute_index(std::string_view token, const char* what, const std::string& name,
                           long line) {
  long i = 0;
  if (!parse_integer(token, i))
    throw InputError(name, std::string(what) + " index " + quote(token) + " is not an integer",
                     line);
  if (i == 0) throw InputError(name, std::string(what) + " index 0 (OBJ counts from 1)", line);
  if (i > kMaxElements || i < -kMaxElements)
    throw InputError(name, std::string(what) + " index " + quote(token) + " is too large", line);
}

// The corners of the 'f' line split into `tokens` (the "f" first), as indices into the `vertices`
// read so far; raises InputError for anything tinyobjloader would misread.
void read_obj_face(const std::vector<std::string_view>& tokens, long vertices,
                   const std::string& name, long line, std::vector<int>& corners) {
  if (tokens.size() < 4)
    throw InputError(
        name, "face with " + std::to_string(tokens.size() - 1) + " vertices (at least 3 needed)",
        line);
  corners.clear();
  std::vector<std::string_view> parts;
  for (size_t k = 1; k < tokens.size(); ++k) {
    // v, v/vt, v//vn or v/vt/vn.
    std::string_view rest = tokens[k];
    for (;;) {
      size_t slash = rest.find('/');
      parts.push_back(rest.substr(0, slash));
      if (slash == std::string_view::npos) break;
      rest.remove_prefix(slash + 1);
    }
    if (parts.size() > 3)
      throw InputError(name, "face corner " + quote(tokens[k]) + " has more than 3 indices", line);
    corners.push_back(
        static_cast<int>(resolve_obj_index(parts[0], vertices, "vertex", name, line)));
    // "v//vn" leaves the texture index empty; any other empty index is an error.
    if (parts.size() >= 2 && !(parts[1].empty() && parts.size() == 3))
      check_attribute_index(parts[1], "texture", name, line);
    if (parts.size() == 3) check_attribute_index(parts[2], "normal", name, line);
    parts.clear();
  }
}

enum class ObjLine { Vertex, Face, Other };

// The kind of line whose first token starts at in.p (spaces skipped).
ObjLine obj_line_kind(const LineCursor& in) {
  if (in.at_token_end<ObjSyntax>() || (in.p + 1 != in.end && !ObjSyntax::ends_token(in.p[1])))
    return ObjLine::Other;
  return *in.p == 'v' ? ObjLine::Vertex : *in.p == 'f' ? ObjLine::Face : ObjLine::Other;
}

// An OBJ texture or normal index that check_attribute_index accepts: nonzero, below int's range.
bool scan_attribute_index(LineCursor& in) {
  if (in.p != in.end && *in.p == '-') ++in.p;
  long i = 0;
  return scan_digits(in, i) && i != 0;
}

// The rest of an 'f' line after the "f" (at in.p) as indices into the `vertices` read so far, when
// every corner is v, v/vt, v//vn or v/vt/vn with plain indices in range; false otherwise.
bool scan_obj_face(LineCursor& in, long vertices, std::vector<int>& corners) {
  int found[kFastCorners];
  int count = 0;
  ++in.p;
  for (;;) {
    in.skip_spaces<ObjSyntax>();
    if (in.p == in.end || is_eol(*in.p)) break;
    const bool relative = *in.p == '-';
    if (relative) ++in.p;
    long i = 0;
    if (!scan_digits(in, i) || i == 0) return false;
    const long v = relative ? vertices - i : i - 1;
    if (v < 0 || v >= vertices) return false;
    if (in.p != in.end && *in.p == '/') {
      ++in.p;
      const bool no_texture = in.p != in.end && *in.p == '/';
      if (no_texture) ++in.p;
      if (!scan_attribute_index(in)) return false;
      if (!no_texture && in.p != in.end && *in.p == '/') {
        ++in.p;
        if (!scan_attribute_index(in)) return false;
      }
    }
    if (!in.at_token_end<ObjSyntax>()) return false;
    if (count == kFastCorners) return false;
    found[count++] = static_cast<int>(v);
  }
  corners.assign(found, found + count);
  return count >= 3;
}

// A face of more than 3 corners, to be triangulated by tinyobjloader. Its triangles go before
// triangle `at` of the direct ones; its corners are corners[first, first + count).
struct ObjPolygon {
  size_t at, first, count;
};

// The triangles tinyobjloader makes of the polygons, merged in file order with the `triangles`
// read directly. tinyobjloader is given a text of its own: the 'v' lines of the polygons' corners
// (the file's own text, so it reads the very same numbers), then each polygon over them followed
// by a separator triangle on an extra vertex, which it passes on unchanged and which tells where
// a polygon's triangles end (a polygon may give fewer than count - 2, or none). How it cuts a
// face depends on the positions of that face's corners alone (a quad along its shorter diagonal,
// larger polygons by ear clipping), so these are the triangles it makes from the whole file. A
// file of triangles needs no tinyobjloader at all: reading one whole with it took two thirds of
// the time, for faces it passes on unchanged.
std::vector<Tri> triangulate_polygons(std::string_view text,
                                      const std::vector<ObjPolygon>& polygons,
                                      const std::vector<int>& corners, std::vector<Tri> triangles,
                                      const std::string& name) {
  // The text of every 'v' line, found again the way parse_obj finds them.
  std::vector<std::string_view> vertex_lines;
  LineCursor in(text, 0, 0);
  while (in.begin_line()) {
    in.skip_spaces<ObjSyntax>();
    if (obj_line_kind(in) == ObjLine::Vertex) vertex_lines.push_back(in.line());
    in.end_line();
  }
  // Vertex 1 is the separator's; original[i] is the file's vertex behind tinyobjloader's i.
  std::string obj = "v 0 0 0\n";
  // Room for the copied lines and the faces, short of renumbered indices outgrowing the originals.
  obj.reserve(text.size() + 8 * polygons.size() + 64);
  back_at_once(obj.data(), obj.capacity());
  std::vector<int> original = {-1}, copy_of(vertex_lines.size(), -1);
  std::string face;
  for (const ObjPolygon& polygon : polygons) {
    face = "f";
    for (size_t k = polygon.first; k < polygon.first + polygon.count; ++k) {
      const int v = corners[k];
      assert(static_cast<size_t>(v) < vertex_lines.size());
      if (copy_of[v] < 0) {
        copy_of[v] = static_cast<int>(original.size());
        original.push_back(v);
        (obj += vertex_lines[v]) += '\n';
      }
      (face += ' ') += std::to_string(copy_of[v] + 1);
    }
    (obj += face) += "\nf 1 1 1\n";
  }

  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromString(obj, std::string(), config)) {
    std::string why = reader.Error();
    why = why.substr(0, why.find('\n'));
    throw InputError(name, "OBJ parser: " + (why.empty() ? std::string("failed") : why));
  }
  if (reader.GetAttrib().vertices.size() != 3 * original.size())
    throw InputError(name,
                     "OBJ parser read " + std::to_string(reader.GetAttrib().vertices.size() / 3) +
                         " vertices where " + std::to_string(original.size()) + " were given");
  std::vector<Tri> out;
  out.reserve(triangles.size() + corners.size());
  size_t next_triangle = 0, polygon = 0;
  const int copies = static_cast<int>(original.size());
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    const std::vector<tinyobj::index_t>& idx = shape.mesh.indices;
    size_t offset = 0;
    for (unsigned char count : shape.mesh.num_face_vertices) {
      if (offset + count > idx.size()) break;
      // After triangulation every face has 3 corners; fan anything else rather than trust it.
      for (size_t k = 1; k + 1 < count; ++k) {
        const int copy[3] = {idx[offset].vertex_index, idx[offset + k].vertex_index,
                             idx[offset + k + 1].vertex_index};
        if (copy[0] == 0 && copy[1] == 0 && copy[2] == 0) {
          ++polygon;
          continue;
        }
        for (int c : copy) {
          if (c < 1 || c >= copies || polygon >= polygons.size())
            throw InputError(name, "OBJ parser returned a bad vertex index");
        }
        while (next_triangle < polygons[polygon].at) out.push_back(triangles[next_triangle++]);
        out.push_back({original[copy[0]], original[copy[1]], original[copy[2]]});
      }
      offset += count;
    }
  }
  while (next_triangle < triangles.size()) out.push_back(triangles[next_triangle++]);
  return out;
}

}  // namespace

Mesh parse_obj(std::string_view text, const std::string& name) {
  reject_binary(text, name, "OBJ");
  text = strip_bom(text);

  // Only 'v' and 'f' lines matter. Everything else (groups, materials, smoothing, lines, points,
  // tags) carries no geometry we use, and tinyobjloader never sees it: it mishandles some of it
  // (each 't' line allocates up to 8192 ints, reals and strings that stay alive, so a 380 KB file
  // of them was measured to need more than 6 GB).
  Mesh mesh;
  std::vector<ObjPolygon> polygons;
  std::vector<int> corners, polygon_corners;
  std::vector<std::string_view> tokens;
  LineCursor in(text, 0, 0);
  while (in.begin_line()) {
    in.skip_spaces<ObjSyntax>();
    const ObjLine kind = obj_line_kind(in);
    if (kind == ObjLine::Vertex) {
      if (static_cast<long>(mesh.V.size()) >= kMaxElements)
        throw InputError(name, "too many vertices", in.number);
      Vec3 p;
      ++in.p;
      if (!scan_position<ObjSyntax>(in, p)) {
        split(in.line(), " \t", tokens);
        p = read_position(tokens, 1, name, in.number);
      }
      push_back_backed(mesh.V, p);
    } else if (kind == ObjLine::Face) {
      const long vertices = static_cast<long>(mesh.V.size());
      if (!scan_obj_face(in, vertices, corners)) {
        split(in.line(), " \t", tokens);
        read_obj_face(tokens, vertices, name, in.number, corners);
      }
      if (corners.size() == 3) {
        push_back_backed(mesh.F, Tri{corners[0], corners[1], corners[2]});
      } else {
        polygons.push_back({mesh.F.size(), polygon_corners.size(), corners.size()});
        polygon_corners.insert(polygon_corners.end(), corners.begin(), corners.end());
      }
    }
    in.end_line();
  }
  if (!polygons.empty())
    mesh.F = triangulate_polygons(text, polygons, polygon_corners, std::move(mesh.F), name);
  return finish_mesh(std::move(mesh), name);
}

std::string format_obj(const Mesh& mesh) {
  std::string out;
  out.reserve(mesh.V.size() * 48 + mesh.F.size() * 24 + 64);
  out += "# written by autocage\n";
  for (const Vec3& p : mesh.V) {
    out += "v ";
    for (int k = 0; k < 3; ++k) {
      append_real(out, p[k]);
      out += k < 2 ? ' ' : '\n';
    }
  }
  for (const Tri& t : mesh.F) {
    out += "f";
    for (int v : t) (out += ' ') += std::to_string(v + 1);
    out += '\n';
  }
  return out;
}

}  // namespace autocage
