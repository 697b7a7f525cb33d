// Object File Format reader and writer.
//
// The reader is the same strict, one forward pass as the OBJ reader (see obj_io.cpp): plain
// vertex and face lines are parsed where they stand, anything else is read again by the
// token-splitting code that owns the error messages. The counts in the header are not trusted
// for allocation: reservations are capped by what the file's size can hold. Faces of more than
// three corners are cut into a fan around their first corner.
#include "core/off_io.h"

#include <vector>

#include "core/errors.h"
#include "core/io_common.h"
#include "core/text_scan.h"

namespace autocage {

using namespace text;

namespace {

// An OFF line's tokens: '#' starts a comment.
void split_off_line(std::string_view line, std::vector<std::string_view>& tokens) {
  split(line.substr(0, line.find('#')), " \t\v\f", tokens);
}

// Lines split into tokens; blank lines are skipped.
class OffLines {
 public:
  explicit OffLines(std::string_view text) : lines_(text) {}
  bool next(std::vector<std::string_view>& tokens) {
    std::string_view line;
    while (lines_.next(line)) {
      split_off_line(line, tokens);
      if (!tokens.empty()) return true;
    }
    return false;
  }
  long number() const { return lines_.number(); }
  size_t position() const { return lines_.position(); }

 private:
  LineReader lines_;
};

// Moves to the next line with a token, in.p on that token; false at the end of the text.
bool next_off_line(LineCursor& in) {
  while (in.begin_line()) {
    in.skip_spaces<OffSyntax>();
    if (!in.at_token_end<OffSyntax>()) return true;
    in.end_line();
  }
  return false;
}

// OFF, COFF, NOFF, CNOFF, STOFF... (ST = texture, C = colour, N = normal). 4OFF and nOFF are
// higher-dimensional and refused.
bool is_off_keyword(std::string_view t) {
  if (t.size() < 3 || t.substr(t.size() - 3) != "OFF") return false;
  std::string_view prefix = t.substr(0, t.size() - 3);
  if (prefix.substr(0, 2) == "ST") prefix.remove_prefix(2);
  if (!prefix.empty() && prefix[0] == 'C') prefix.remove_prefix(1);
  if (!prefix.empty() && prefix[0] == 'N') prefix.remove_prefix(1);
  return prefix.empty();
}

// The corners of the face line split into `tokens`, which index the `nv` vertices.
void read_off_face(const std::vector<std::string_view>& tokens, long nv, const std::string& name,
                   long line, std::vector<int>& corners) {
  long size = 0;
  if (!parse_integer(tokens[0], size))
    throw InputError(name, "face size " + quote(tokens[0]) + " is not an integer", line);
  if (size < 3)
    throw InputError(name, "face with " + std::to_string(size) + " vertices (at least 3 needed)",
                     line);
  if (static_cast<long>(tokens.size()) - 1 < size)
    throw InputError(name,
                     "face lists " + std::to_string(size) + " vertices but has " +
                         std::to_string(tokens.size() - 1) + " indices",
                     line);
  corners.clear();
  for (long k = 1; k <= size; ++k) {
    long index = 0;
    if (!parse_integer(tokens[k], index))
      throw InputError(name, "vertex index " + quote(tokens[k]) + " is not an integer", line);
    if (index < 0 || index >= nv)
      throw InputError(
          name,
          "vertex index " + quote(tokens[k]) + " out of range [0, " + std::to_string(nv) + ")",
          line);
    corners.push_back(static_cast<int>(index));
  }
  // Tokens after the indices are a colour, which is ignored.
}

// The face at in.p when its size and indices are plain numbers, the indices in range; false
// otherwise.
bool scan_off_face(LineCursor& in, long nv, std::vector<int>& corners) {
  long size = 0;
  if (!scan_digits(in, size) || !in.at_token_end<OffSyntax>() || size < 3 || size > kFastCorners)
    return false;
  corners.resize(static_cast<size_t>(size));
  for (int& corner : corners) {
    in.skip_spaces<OffSyntax>();
    long index = 0;
    if (in.at_token_end<OffSyntax>() || !scan_digits(in, index) || !in.at_token_end<OffSyntax>() ||
        index >= nv)
      return false;
    corner = static_cast<int>(index);
  }
  return true;
}

}  // namespace

Mesh parse_off(std::string_view text, const std::string& name) {
  reject_binary(text, name, "OFF");
  text = strip_bom(text);
  OffLines lines(text);
  std::vector<std::string_view> tokens;
  if (!lines.next(tokens)) throw InputError(name, "no OFF header (only blanks or comments)");

  size_t first_count = 0;
  long value = 0;
  if (is_off_keyword(tokens[0])) {
    if (tokens.size() > 1 && iequals(tokens[1], "BINARY"))
      throw InputError(name, "binary OFF is not supported", lines.number());
    first_count = 1;
    if (tokens.size() == 1) {
      if (!lines.next(tokens))
        throw InputError(name, "file ends before the vertex and face counts", lines.number());
      first_count = 0;
    }
  } else if (!parse_integer(tokens[0], value)) {
    throw InputError(name, "not an OFF file: starts with " + quote(tokens[0]), lines.number());
  }
  // The header keyword may be omitted, or followed by the counts on the same line.
  long counts[2] = {0, 0};
  if (tokens.size() < first_count + 2)
    throw InputError(name, "expected vertex and face counts", lines.number());
  for (int k = 0; k < 2; ++k) {
    std::string_view t = tokens[first_count + k];
    if (!parse_integer(t, counts[k]))
      throw InputError(name, "count " + quote(t) + " is not an integer", lines.number());
    if (counts[k] < 0)
      throw InputError(
          name, std::string(k == 0 ? "vertex" : "face") + " count " + quote(t) + " is negative",
          lines.number());
    if (counts[k] > kMaxElements)
      throw InputError(
          name, std::string(k == 0 ? "vertex" : "face") + " count " + quote(t) + " is too large",
          lines.number());
  }
  const long nv = counts[0], nf = counts[1];

  Mesh mesh;
  // A vertex line takes at least 6 bytes ("0 0 0\n") and a face line 8, so a lying count cannot
  // make us reserve more than the file could hold.
  // Backed only as far as 16-byte lines would fill them, so that a count that lies costs no more
  // memory than the file itself.
  reserve_backed(mesh.V, static_cast<size_t>(std::min<long>(nv, text.size() / 6 + 1)),
                 text.size() / 16);
  reserve_backed(mesh.F, static_cast<size_t>(std::min<long>(nf, text.size() / 8 + 1)),
                 text.size() / 16);
  LineCursor in(text, lines.position(), lines.number());
  for (long i = 0; i < nv; ++i) {
    if (!next_off_line(in))
      throw InputError(
          name, "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices",
          in.number);
    // Anything after x y z (normals, colours, texture coordinates) is ignored.
    Vec3 p;
    if (!scan_position<OffSyntax>(in, p)) {
      split_off_line(in.line(), tokens);
      p = read_position(tokens, 0, name, in.number);
    }
    mesh.V.push_back(p);
    in.end_line();
  }
  std::vector<int> corners;
  for (long i = 0; i < nf; ++i) {
    if (!next_off_line(in))
      throw InputError(
          name, "file ends after " + std::to_string(i) + " of " + std::to_string(nf) + " faces",
          in.number);
    if (!scan_off_face(in, nv, corners)) {
      split_off_line(in.line(), tokens);
      read_off_face(tokens, nv, name, in.number, corners);
    }
    const RepeatedCorner repeat = find_repeated_corner(corners.data(), corners.size());
    if (repeat.found())
      throw InputError(name, repeated_corner_problem(repeat, corners[repeat.first]), in.number);
    for (size_t k = 1; k + 1 < corners.size(); ++k)
      mesh.F.push_back({corners[0], corners[k], corners[k + 1]});
    in.end_line();
  }
  return finish_mesh(std::move(mesh), name);
}

std::string format_off(const Mesh& mesh) {
  std::string out;
  out.reserve(mesh.V.size() * 48 + mesh.F.size() * 24 + 64);
  out += "OFF\n" + std::to_string(mesh.V.size()) + " " + std::to_string(mesh.F.size()) + " 0\n";
  for (const Vec3& p : mesh.V) {
    for (int k = 0; k < 3; ++k) {
      append_real(out, p[k]);
      out += k < 2 ? ' ' : '\n';
    }
  }
  for (const Tri& t : mesh.F) {
    out += "3";
    for (int v : t) (out += ' ') += std::to_string(v);
    out += '\n';
  }
  return out;
}

}  // namespace autocage
