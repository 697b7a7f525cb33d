// Wavefront OBJ reader and writer.
//
// The reader is a strict pass over untrusted text that refuses, with the file name and the line,
// anything a later stage could trip on (non-finite coordinates, indices out of range, faces with
// fewer than three corners, meshes with no area). It reads the file in one forward pass: the
// plain 'v' and 'f' lines, nearly all of a real file, are parsed where they stand (text_scan.h's
// fast path), and any other line is read again by the token-splitting code that owns the error
// messages. Positions are ours, from std::from_chars, correctly rounded: tinyobjloader's parser
// is not (about half of the %.17g values format_obj writes come back one ulp off), and it reads
// "nan" or "abc" as 0.
//
// tinyobjloader triangulates the polygons: when our pass has accepted a file with faces of more
// than three corners, tinyobjloader reads the same bytes, and the mesh's faces are its triangles
// (it passes triangles on unchanged; a quad is cut along its shorter diagonal, a larger polygon by
// ear clipping). A file of triangles needs nothing from it. Since it reads the whole file, our
// pass also refuses the lines it would fail on or be made to over-allocate by (see "Lines
// tinyobjloader reads"), and it is only trusted as far as its answer agrees with ours: as many
// vertices, every index in range.
#include "core/obj_io.h"

#include <tiny_obj_loader.h>

#include <istream>
#include <streambuf>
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

// The indices of an OBJ corner ("v", "v/vt", "v//vn" or "v/vt/vn"), empty ones kept.
void split_corner(std::string_view corner, std::vector<std::string_view>& parts) {
  parts.clear();
  for (;;) {
    const size_t slash = corner.find('/');
    parts.push_back(corner.substr(0, slash));
    if (slash == std::string_view::npos) return;
    corner.remove_prefix(slash + 1);
  }
}

// Checks the texture and normal indices of a corner split by split_corner into at most 3 parts.
void check_corner_attributes(const std::vector<std::string_view>& parts, const std::string& name,
                             long line) {
  // "v//vn" leaves the texture index empty; any other empty index is an error.
  if (parts.size() >= 2 && !(parts[1].empty() && parts.size() == 3))
    check_attribute_index(parts[1], "texture", name, line);
  if (parts.size() == 3) check_attribute_index(parts[2], "normal", name, line);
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
    split_corner(tokens[k], parts);
    if (parts.size() > 3)
      throw InputError(name, "face corner " + quote(tokens[k]) + " has more than 3 indices", line);
    corners.push_back(
        static_cast<int>(resolve_obj_index(parts[0], vertices, "vertex", name, line)));
    check_corner_attributes(parts, name, line);
  }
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

// ---------------------------------------------------------------------------------------------
// Lines tinyobjloader reads
//
// Lines with no geometry for us that tinyobjloader still interprets when it reads a file: it
// fails on an 'l' or 'p' index of 0 and on a negative 'vw' joint, sizes a tag's tables by the
// counts its 't' line declares (up to 8192 each, whatever follows), and copies every tag read so
// far into each group that has faces.

// Counts a file's tags and groups as tinyobjloader would copy them.
struct TagCopies {
  long tag_entries = 0;  // every tag, and every value one declares
  long groups = 0;       // 'g' and 'o' lines
};

// Checks one corner of an 'l' or 'p' line, as an 'f' line's but for the range of its vertex.
void check_element_corner(std::string_view corner, const std::string& name, long line,
                          std::vector<std::string_view>& parts) {
  split_corner(corner, parts);
  if (parts.size() > 3)
    throw InputError(name, "corner " + quote(corner) + " has more than 3 indices", line);
  check_attribute_index(parts[0], "vertex", name, line);
  check_corner_attributes(parts, name, line);
}

// "vw VERTEX JOINT WEIGHT [JOINT WEIGHT ...]": each joint a count, each weight a number.
// (tinyobjloader reads a missing pair as joint -1, and fails on it.)
void check_weight_line(const std::vector<std::string_view>& tokens, const std::string& name,
                       long line) {
  if (tokens.size() < 4 || tokens.size() % 2 != 0)
    throw InputError(name, "skin weight line is not 'vw VERTEX JOINT WEIGHT ...'", line);
  for (size_t k = 2; k < tokens.size(); k += 2) {
    if (tokens[k].find_first_not_of("0123456789") != std::string_view::npos)
      throw InputError(name, "skin weight joint " + quote(tokens[k]) + " is not a count", line);
    double weight = 0;
    if (parse_real(tokens[k + 1], weight) != Number::Ok)
      throw InputError(name, "skin weight " + quote(tokens[k + 1]) + " is not a number", line);
  }
}

// "t NAME INTS/REALS/STRINGS VALUES...": no more values declared than the line holds.
void check_tag_line(const std::vector<std::string_view>& tokens, const std::string& name, long line,
                    TagCopies& copies, std::vector<std::string_view>& parts) {
  long declared = 0;
  if (tokens.size() >= 3) {
    split_corner(tokens[2], parts);
    if (parts.size() > 3)
      throw InputError(name, "tag sizes " + quote(tokens[2]) + " are not INTS/REALS/STRINGS", line);
    for (std::string_view part : parts) {
      long n = 0;
      if (!parse_integer(part, n) || n < 0)
        throw InputError(name, "tag size " + quote(part) + " is not a count", line);
      declared += n;
    }
    const long values = static_cast<long>(tokens.size()) - 3;
    if (declared > values)
      throw InputError(
          name,
          "tag declares " + std::to_string(declared) + " values but has " + std::to_string(values),
          line);
  }
  copies.tag_entries += 1 + declared;
}

enum class ObjLine { Vertex, Face, Elements, Weights, Tag, Group, Other };

// The kind of line whose first token starts at in.p (spaces skipped).
ObjLine obj_line_kind(const LineCursor& in) {
  if (in.at_token_end<ObjSyntax>()) return ObjLine::Other;
  const char c = *in.p;
  if (in.p + 1 == in.end || ObjSyntax::ends_token(in.p[1])) {
    switch (c) {
      case 'v':
        return ObjLine::Vertex;
      case 'f':
        return ObjLine::Face;
      case 'l':
      case 'p':
        return ObjLine::Elements;
      case 't':
        return ObjLine::Tag;
      case 'g':
      case 'o':
        return ObjLine::Group;
      default:
        return ObjLine::Other;
    }
  }
  if (c == 'v' && in.p[1] == 'w' && (in.p + 2 == in.end || ObjSyntax::ends_token(in.p[2])))
    return ObjLine::Weights;
  return ObjLine::Other;
}

// tinyobjloader reads from a stream; this one reads the text where it is, without a copy.
class TextBuffer : public std::streambuf {
 public:
  explicit TextBuffer(std::string_view text) {
    char* begin = const_cast<char*>(text.data());  // only ever read
    setg(begin, begin, begin + text.size());
  }
};

// The triangles tinyobjloader makes of the file `text`, which our pass has accepted with
// `vertices` vertices.
std::vector<Tri> tinyobj_triangles(std::string_view text, size_t vertices,
                                   const std::string& name) {
  TextBuffer buffer(text);
  std::istream stream(&buffer);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warning, error;
  // No material reader: 'mtllib' lines are skipped, not followed to other files.
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warning, &error, &stream, nullptr,
                        /*triangulate=*/true, /*default_vcols_fallback=*/false)) {
    error = error.substr(0, error.find('\n'));
    throw InputError(name, "OBJ parser: " + (error.empty() ? std::string("failed") : error));
  }
  if (attrib.vertices.size() != 3 * vertices)
    throw InputError(name, "OBJ parser read " + std::to_string(attrib.vertices.size() / 3) +
                               " vertices where there are " + std::to_string(vertices));
  size_t corners = 0;
  for (const tinyobj::shape_t& shape : shapes) corners += shape.mesh.indices.size();
  std::vector<Tri> triangles;
  reserve_backed(triangles, corners / 3, corners / 3);
  const int nv = static_cast<int>(vertices);
  for (const tinyobj::shape_t& shape : shapes) {
    const std::vector<tinyobj::index_t>& idx = shape.mesh.indices;
    for (unsigned char count : shape.mesh.num_face_vertices) {
      if (count != 3)
        throw InputError(name, "OBJ parser left a face of " + std::to_string(count) + " corners");
    }
    if (idx.size() != 3 * shape.mesh.num_face_vertices.size())
      throw InputError(name, "OBJ parser returned faces that do not match their corners");
    for (size_t k = 0; k < idx.size(); k += 3) {
      const Tri t = {idx[k].vertex_index, idx[k + 1].vertex_index, idx[k + 2].vertex_index};
      for (int v : t) {
        if (v < 0 || v >= nv) throw InputError(name, "OBJ parser returned a bad vertex index");
      }
      triangles.push_back(t);
    }
  }
  return triangles;
}

}  // namespace

Mesh parse_obj(std::string_view text, const std::string& name) {
  reject_binary(text, name, "OBJ");
  text = strip_bom(text);

  // Only 'v' and 'f' lines carry geometry we use. Of the rest (groups, materials, smoothing,
  // lines, points, tags), what tinyobjloader would misread is checked.
  Mesh mesh;
  bool polygons = false;
  TagCopies copies;
  std::vector<int> corners;
  std::vector<std::string_view> tokens, parts;
  LineCursor in(text, 0, 0);
  while (in.begin_line()) {
    in.skip_spaces<ObjSyntax>();
    switch (obj_line_kind(in)) {
      case ObjLine::Vertex: {
        if (static_cast<long>(mesh.V.size()) >= kMaxElements)
          throw InputError(name, "too many vertices", in.number);
        Vec3 p;
        ++in.p;
        if (!scan_position<ObjSyntax>(in, p)) {
          split(in.line(), " \t", tokens);
          p = read_position(tokens, 1, name, in.number);
        }
        push_back_backed(mesh.V, p);
        break;
      }
      case ObjLine::Face: {
        const long vertices = static_cast<long>(mesh.V.size());
        if (!scan_obj_face(in, vertices, corners)) {
          split(in.line(), " \t", tokens);
          read_obj_face(tokens, vertices, name, in.number, corners);
        }
        // Polygons are left to tinyobjloader, whose triangles then replace these.
        if (corners.size() == 3) {
          push_back_backed(mesh.F, Tri{corners[0], corners[1], corners[2]});
        } else {
          const RepeatedCorner repeat = find_repeated_corner(corners.data(), corners.size());
          if (repeat.found())
            throw InputError(name, repeated_corner_problem(repeat, corners[repeat.first] + 1),
                             in.number);
          polygons = true;
        }
        break;
      }
      case ObjLine::Elements:
        // tinyobjloader fails on "p " followed by blanks only.
        split(in.line(), " \t", tokens);
        if (tokens.size() < 2)
          throw InputError(name, "'" + std::string(tokens[0]) + "' line lists no vertices",
                           in.number);
        for (size_t k = 1; k < tokens.size(); ++k)
          check_element_corner(tokens[k], name, in.number, parts);
        break;
      case ObjLine::Weights:
        split(in.line(), " \t", tokens);
        check_weight_line(tokens, name, in.number);
        break;
      case ObjLine::Tag:
        split(in.line(), " \t", tokens);
        check_tag_line(tokens, name, in.number, copies, parts);
        break;
      case ObjLine::Group:
        ++copies.groups;
        break;
      case ObjLine::Other:
        break;
    }
    in.end_line();
  }
  if (polygons) {
    constexpr long kMaxTagCopies = 1 << 24;
    if (copies.tag_entries > 0 && copies.tag_entries > kMaxTagCopies / (copies.groups + 1))
      throw InputError(name, std::to_string(copies.tag_entries) + " tag entries ('t' lines) in " +
                                 std::to_string(copies.groups) +
                                 " groups: too many to copy into every group");
    mesh.F = tinyobj_triangles(text, mesh.V.size(), name);
  }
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
