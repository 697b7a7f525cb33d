// Mesh readers and writers for OBJ, OFF and STL.
//
// The idea: every reader is a strict pass over untrusted text or bytes that refuses, with the
// file name and the line, anything a later stage could trip on (non-finite coordinates, indices
// out of range, faces with fewer than three corners, counts that lie, meshes with no area). No
// allocation is sized by a count read from the file before the data is there: reservations are
// capped by what the file's size can hold.
//
// OBJ and OFF are read in one forward pass over the file's bytes (read() into one buffer): the
// plain element lines, nearly all of a real file, are parsed where they stand, and any other line
// is read again by the token-splitting code that owns the error messages (see "The fast path").
// Positions come from std::from_chars, correctly rounded.
// tinyobjloader is permissive (it reads "nan" or "abc" as 0, skips faces with bad indices) and its
// number parser is not correctly rounded (about half of the %.17g values written by write_mesh
// come back one ulp off), so each 'v' and 'f' line is validated by us. A triangle 'f' line is
// taken as it stands (tinyobjloader would pass it on unchanged); tinyobjloader triangulates the
// faces of more than 3 corners, and sees only those (see triangulate_polygons).
// STL has no indices: identical positions are merged in order of first appearance.
// Writers produce the shortest text that reads back to the same doubles (std::to_chars) and go
// through write_file_atomic, so a failure never leaves a half-written file behind.
#include "core/mesh_io.h"

#include <fcntl.h>
#include <locale.h>
#include <sys/stat.h>
#include <tiny_obj_loader.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <charconv>
#include <clocale>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string_view>

#include "core/errors.h"
#include "core/memory.h"

namespace autocage {
namespace {

namespace fs = std::filesystem;

constexpr long kMaxElements = std::numeric_limits<int>::max();

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    // Equal bytes need no tolower, a call into the C library per byte.
    if (a[i] != b[i] && std::tolower(static_cast<unsigned char>(a[i])) !=
                            std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

// A token from the file, shortened and with control bytes escaped, so messages stay one line.
std::string quote(std::string_view token) {
  constexpr size_t kMax = 24;
  std::string out = "'";
  for (size_t i = 0; i < token.size() && i < kMax; ++i) {
    unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (token.size() > kMax) out += "...";
  return out + "'";
}

// Powers of ten that doubles hold exactly.
constexpr double kExactPowersOfTen[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                        1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

// A decimal with no exponent and at most 15 digits (as coordinates are mostly written), end moved
// past it; false for anything else. Its value is m / 10^k with m < 10^15 < 2^53 and k <= 15, both
// exact doubles, so one division, correctly rounded, gives the correctly rounded value: the very
// double from_chars gives (Clinger's fast path), for a third of the time.
bool parse_short_decimal(const char*& p, const char* end, double& value) {
  const char* q = p;
  const bool negative = q != end && *q == '-';
  if (negative) ++q;
  uint64_t m = 0;
  int digits = 0, fraction = 0;
  for (; q != end && static_cast<unsigned char>(*q - '0') < 10; ++q, ++digits)
    m = 10 * m + static_cast<uint64_t>(*q - '0');
  if (q != end && *q == '.') {
    for (++q; q != end && static_cast<unsigned char>(*q - '0') < 10; ++q, ++digits, ++fraction)
      m = 10 * m + static_cast<uint64_t>(*q - '0');
  }
  if (digits == 0 || digits > 15 || (q != end && (*q == 'e' || *q == 'E'))) return false;
  const double v = static_cast<double>(m) / kExactPowersOfTen[fraction];
  value = negative ? -v : v;
  p = q;
  return true;
}

enum class Number { Ok, NotANumber, OutOfRange };

Number parse_real(std::string_view token, double& value) {
  const char* begin = token.data();
  const char* end = begin + token.size();
  // from_chars rejects a leading '+', which OBJ and OFF writers do emit.
  if (begin != end && *begin == '+' && end - begin > 1 && begin[1] != '-') ++begin;
  const char* stop = begin;
  if (parse_short_decimal(stop, end, value) && stop == end) return Number::Ok;
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ptr != end || begin == end) return Number::NotANumber;
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports underflow (1e-400) like overflow; an underflow is a legal zero. strtod
    // tells them apart, in the "C" locale whatever the program's locale is.
    static const locale_t c_locale = ::newlocale(LC_ALL_MASK, "C", static_cast<locale_t>(0));
    std::string copy(begin, end);
    value = ::strtod_l(copy.c_str(), nullptr, c_locale);
    return std::isfinite(value) ? Number::Ok : Number::OutOfRange;
  }
  return ec == std::errc() ? Number::Ok : Number::NotANumber;
}

bool parse_integer(std::string_view token, long& value) {
  const char* begin = token.data();
  const char* end = begin + token.size();
  if (begin != end && *begin == '+' && end - begin > 1 && begin[1] != '-') ++begin;
  long long v = 0;
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ptr != end || begin == end) return false;
  if (ec == std::errc::result_out_of_range) {
    v = *begin == '-' ? std::numeric_limits<long long>::min()
                      : std::numeric_limits<long long>::max();
  } else if (ec != std::errc()) {
    return false;
  }
  // Clamped so that any count or index beyond int's range fails a later range check.
  value = static_cast<long>(std::clamp<long long>(v, -kMaxElements - 1, kMaxElements + 1));
  return true;
}

// Splits at any of `separators`, dropping empty pieces.
void split(std::string_view line, std::string_view separators, std::vector<std::string_view>& out) {
  out.clear();
  size_t i = 0;
  while (i < line.size()) {
    size_t start = line.find_first_not_of(separators, i);
    if (start == std::string_view::npos) break;
    size_t stop = line.find_first_of(separators, start);
    if (stop == std::string_view::npos) stop = line.size();
    out.push_back(line.substr(start, stop - start));
    i = stop;
  }
}

// Lines ending in "\n", "\r\n" or "\r" (as tinyobjloader splits them), numbered from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    size_t stop = text_.find_first_of("\r\n", pos_);
    if (stop == std::string_view::npos) stop = text_.size();
    line = text_.substr(pos_, stop - pos_);
    pos_ = stop;
    if (pos_ < text_.size() && text_[pos_] == '\r') ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '\n' && (stop == pos_ || text_[pos_ - 1] == '\r'))
      ++pos_;
    ++number_;
    return true;
  }
  long number() const { return number_; }
  size_t position() const { return pos_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  long number_ = 0;
};

std::string_view strip_bom(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return text;
}

// The line (numbered as LineReader does) that holds byte `pos`.
long line_of(std::string_view text, size_t pos) {
  long line = 1;
  for (size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n' || (text[i] == '\r' && (i + 1 >= text.size() || text[i + 1] != '\n')))
      ++line;
  }
  return line;
}

bool is_control(unsigned char c) {
  return (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f') || c == 0x7f;
}

// Where the first control byte (is_control) is, or the text's size. Every byte of a file goes
// through here, so blocks of 64 are tested without a branch per byte (the compiler makes vector
// code of that) and only a block that holds a bad byte is searched for it.
size_t first_control(std::string_view text) {
  const auto* bytes = reinterpret_cast<const uint8_t*>(text.data());
  constexpr size_t kBlock = 64;
  size_t from = 0;
  for (; from + kBlock <= text.size(); from += kBlock) {
    // is_control without branches, in byte arithmetic so that a vector lane is one byte: below
    // '\t', from 0x0e to 0x1f, or DEL.
    uint8_t bad = 0;
    for (size_t i = from; i < from + kBlock; ++i) {
      const uint8_t c = bytes[i];
      bad |= static_cast<uint8_t>(c < 0x09) | static_cast<uint8_t>(uint8_t(c - 0x0e) < 0x12) |
             static_cast<uint8_t>(c == 0x7f);
    }
    if (bad) break;
  }
  while (from < text.size() && !is_control(bytes[from])) ++from;
  return from;
}

// A text format holding control bytes is binary data or corruption (and tinyobjloader would stop
// reading a line at a NUL).
void reject_binary(std::string_view text, const std::string& name, const char* format) {
  const size_t bad = first_control(text);
  if (bad == text.size()) return;
  char byte[8];
  std::snprintf(byte, sizeof byte, "0x%02x", static_cast<unsigned char>(text[bad]));
  throw InputError(name,
                   std::string("binary data (byte ") + byte + ") in a text " + format + " file",
                   line_of(text, bad));
}

// vector::reserve with the first `backed` elements of the new block backed at once.
template <class T>
void reserve_backed(std::vector<T>& v, size_t n, size_t backed) {
  if (n <= v.capacity()) return;
  std::vector<T> larger;
  larger.reserve(n);
  back_at_once(larger.data(), std::min(n, backed) * sizeof(T));
  larger.insert(larger.end(), v.begin(), v.end());
  v.swap(larger);
}

// vector::push_back for a vector of unknown final size, growing through reserve_backed.
template <class T>
void push_back_backed(std::vector<T>& v, const T& x) {
  if (v.size() == v.capacity()) {
    const size_t n = std::max<size_t>(1024, 2 * v.capacity());
    reserve_backed(v, n, n);
  }
  v.push_back(x);
}

Vec3 read_position(const std::vector<std::string_view>& tokens, size_t first,
                   const std::string& name, long line) {
  if (tokens.size() < first + 3)
    throw InputError(
        name, "vertex needs 3 coordinates, found " + std::to_string(tokens.size() - first), line);
  Vec3 p;
  for (int k = 0; k < 3; ++k) {
    std::string_view t = tokens[first + k];
    switch (parse_real(t, p[k])) {
      case Number::NotANumber:
        throw InputError(name, "coordinate " + quote(t) + " is not a number", line);
      case Number::OutOfRange:
        throw InputError(name, "coordinate " + quote(t) + " is out of range", line);
      case Number::Ok:
        break;
    }
    if (!std::isfinite(p[k]))
      throw InputError(name, "coordinate " + quote(t) + " is not finite", line);
  }
  return p;
}

// The checks every reader shares once the mesh is built.
Mesh finish_mesh(Mesh mesh, const std::string& name) {
  if (mesh.F.empty()) {
    throw InputError(name, mesh.V.empty()
                               ? "no vertices and no faces"
                               : "no faces (" + std::to_string(mesh.V.size()) + " vertices only)");
  }
  bool has_area = false;
  for (int f = 0; f < static_cast<int>(mesh.F.size()) && !has_area; ++f)
    has_area = face_area(mesh, f) > 0;
  if (!has_area)
    throw InputError(name,
                     "all " + std::to_string(mesh.F.size()) + " faces are degenerate (zero area)");
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// The fast path for OBJ and OFF element lines
//
// A 'v' or 'f' line (OBJ) or a vertex or face line (OFF) is read by a pointer moving forward over
// the text: numbers are parsed where they stand, with no token list and no copy. It accepts only
// lines of the plain shape (numbers where numbers belong, finite coordinates, indices in range)
// and gives up on anything else, which the token-splitting code then reads again from the start
// of the line: that code owns every error message and every unusual case (an underflow to zero,
// a huge index, a face of many corners), so both paths read every line the same way.

bool is_eol(char c) { return c == '\n' || c == '\r'; }

// What separates tokens: OBJ splits at space and tab only (as tinyobjloader does); OFF also at
// \v and \f, and a '#' ends its tokens for the rest of the line.
struct ObjSyntax {
  static bool is_space(char c) { return c == ' ' || c == '\t'; }
  static bool ends_token(char c) { return is_space(c) || is_eol(c); }
};
struct OffSyntax {
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
  static bool ends_token(char c) { return is_space(c) || is_eol(c) || c == '#'; }
};

// A cursor over lines numbered as LineReader numbers them.
struct LineCursor {
  const char* p;      // inside the current line
  const char* end;    // of the text
  const char* start;  // of the current line
  long number;        // of the current line

  LineCursor(std::string_view text, size_t pos, long lines_before)
      : p(text.data() + pos), end(text.data() + text.size()), start(p), number(lines_before) {}

  // Moves to the line at p; false at the end of the text.
  bool begin_line() {
    if (p == end) return false;
    start = p;
    ++number;
    return true;
  }
  // Moves p past the current line's end ("\n", "\r\n" or "\r").
  void end_line() {
    while (p != end && !is_eol(*p)) ++p;
    if (p == end) return;
    if (*p++ == '\r' && p != end && *p == '\n') ++p;
  }
  std::string_view line() const {
    const char* stop = start;
    while (stop != end && !is_eol(*stop)) ++stop;
    return std::string_view(start, static_cast<size_t>(stop - start));
  }
  template <class Syntax>
  void skip_spaces() {
    while (p != end && Syntax::is_space(*p)) ++p;
  }
  template <class Syntax>
  bool at_token_end() const {
    return p == end || Syntax::ends_token(*p);
  }
};

// A finite coordinate that parse_real would read the same way, p moved past it; false for
// anything else. from_chars may be given the rest of the text: no token end is part of a number.
template <class Syntax>
bool scan_real(LineCursor& in, double& value) {
  const char* begin = in.p;
  if (*begin == '+' && begin + 1 != in.end && begin[1] != '-' && !Syntax::ends_token(begin[1]))
    ++begin;
  if (parse_short_decimal(begin, in.end, value)) {
    in.p = begin;
    return in.at_token_end<Syntax>();
  }
  const auto [stop, ec] = std::from_chars(begin, in.end, value);
  if (ec != std::errc() || !std::isfinite(value)) return false;
  in.p = stop;
  return in.at_token_end<Syntax>();
}

// The next token's first three coordinates, p moved past them; false if the line has fewer
// tokens or one of them is not a plain finite number.
template <class Syntax>
bool scan_position(LineCursor& in, Vec3& position) {
  for (int k = 0; k < 3; ++k) {
    in.skip_spaces<Syntax>();
    if (in.at_token_end<Syntax>() || !scan_real<Syntax>(in, position[k])) return false;
  }
  return true;
}

// Faces with more corners than this are left to the token-splitting code.
constexpr int kFastCorners = 16;

// 1 to 9 decimal digits (so below int's range), p moved past them.
bool scan_digits(LineCursor& in, long& value) {
  const char* first = in.p;
  long v = 0;
  while (in.p != in.end && static_cast<unsigned char>(*in.p - '0') < 10 && in.p - first < 10)
    v = 10 * v + (*in.p++ - '0');
  value = v;
  return in.p != first && in.p - first <= 9;
}

// ---------------------------------------------------------------------------------------------
// OBJ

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

// ---------------------------------------------------------------------------------------------
// OFF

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
    for (size_t k = 1; k + 1 < corners.size(); ++k)
      mesh.F.push_back({corners[0], corners[k], corners[k + 1]});
    in.end_line();
  }
  return finish_mesh(std::move(mesh), name);
}

// ---------------------------------------------------------------------------------------------
// STL

// Gives each distinct position one index, in order of first appearance. An open-addressing table
// of indices into the mesh's positions, at most half full: no allocation per position, which made
// a hash map take a second for the 2.8M corners of a 940k-triangle file.
class VertexMerger {
 public:
  explicit VertexMerger(Mesh& mesh) : mesh_(mesh), slots_(1024, -1) {}
  int index(const Vec3& p) {
    const size_t mask = slots_.size() - 1;
    for (size_t s = hash(p) & mask;; s = (s + 1) & mask) {
      if (slots_[s] < 0) {
        slots_[s] = static_cast<int>(mesh_.V.size());
        push_back_backed(mesh_.V, p);
        if (2 * mesh_.V.size() > slots_.size()) grow();
        return static_cast<int>(mesh_.V.size()) - 1;
      }
      // == holds for -0.0 against 0.0, and coordinates are finite.
      const Vec3& q = mesh_.V[static_cast<size_t>(slots_[s])];
      if (q.x() == p.x() && q.y() == p.y() && q.z() == p.z()) return slots_[s];
    }
  }

 private:
  static size_t hash(const Vec3& p) {
    uint64_t h = 0;
    for (int k = 0; k < 3; ++k) {
      // +0.0 turns -0.0 into 0.0, so both land in the same place.
      const double d = p[k] + 0.0;
      uint64_t bits;
      std::memcpy(&bits, &d, sizeof bits);
      h = (h ^ bits) * 0x9e3779b97f4a7c15ull;
      h ^= h >> 32;
    }
    return static_cast<size_t>(h);
  }
  void grow() {
    slots_.assign(2 * slots_.size(), -1);
    const size_t mask = slots_.size() - 1;
    for (size_t v = 0; v < mesh_.V.size(); ++v) {
      size_t s = hash(mesh_.V[v]) & mask;
      while (slots_[s] >= 0) s = (s + 1) & mask;
      slots_[s] = static_cast<int>(v);
    }
  }
  Mesh& mesh_;
  std::vector<int> slots_;  // -1 where empty
};

Mesh parse_stl_binary(std::string_view data, uint32_t count, const std::string& name) {
  Mesh mesh;
  reserve_backed(mesh.F, count, count);
  VertexMerger merger(mesh);
  for (uint32_t i = 0; i < count; ++i) {
    const char* record = data.data() + 84 + 50 * static_cast<size_t>(i);
    Tri t;
    for (int c = 0; c < 3; ++c) {
      float xyz[3];
      std::memcpy(xyz, record + 12 + 12 * c, sizeof xyz);  // little-endian, as is the host
      Vec3 p(xyz[0], xyz[1], xyz[2]);
      if (!p.allFinite())
        throw InputError(name, "triangle " + std::to_string(i + 1) + " of " +
                                   std::to_string(count) + " has a non-finite coordinate");
      t[c] = merger.index(p);
    }
    mesh.F.push_back(t);
  }
  return finish_mesh(std::move(mesh), name);
}

// ASCII STL, read as a stream of whitespace-separated tokens that remember their line.
class StlTokens {
 public:
  explicit StlTokens(std::string_view text) : in_(text, 0, 0) {}
  bool next(std::string_view& token) {
    for (;;) {
      if (!in_line_ && !(in_line_ = in_.begin_line())) return false;
      in_.skip_spaces<OffSyntax>();
      if (in_.p != in_.end && !is_eol(*in_.p)) break;
      in_.end_line();
      in_line_ = false;
    }
    const char* first = in_.p;
    while (in_.p != in_.end && !OffSyntax::is_space(*in_.p) && !is_eol(*in_.p)) ++in_.p;
    token = std::string_view(first, static_cast<size_t>(in_.p - first));
    return true;
  }
  void skip_line() {
    while (in_.p != in_.end && !is_eol(*in_.p)) ++in_.p;
  }
  long line() const { return in_.number; }

 private:
  LineCursor in_;
  bool in_line_ = false;  // a line has begun and its end not been passed
};

Mesh parse_stl_ascii(std::string_view text, const std::string& name) {
  text = strip_bom(text);
  StlTokens in(text);
  std::string_view tok;
  auto expect = [&](std::string_view keyword) {
    if (!in.next(tok))
      throw InputError(name, "file ends where '" + std::string(keyword) + "' was expected",
                       in.line());
    if (!iequals(tok, keyword))
      throw InputError(name, "expected '" + std::string(keyword) + "', found " + quote(tok),
                       in.line());
  };
  auto read_number = [&](const char* what) {
    if (!in.next(tok)) throw InputError(name, std::string("file ends inside a ") + what, in.line());
    double v = 0;
    Number r = parse_real(tok, v);
    if (r == Number::NotANumber)
      throw InputError(name, std::string(what) + " value " + quote(tok) + " is not a number",
                       in.line());
    if (r == Number::OutOfRange || !std::isfinite(v))
      throw InputError(name, std::string(what) + " value " + quote(tok) + " is not finite",
                       in.line());
    return v;
  };

  Mesh mesh;
  VertexMerger merger(mesh);
  std::vector<int> loop;
  expect("solid");
  in.skip_line();  // the solid's name is free text
  for (;;) {
    if (!in.next(tok)) throw InputError(name, "file ends without 'endsolid'", in.line());
    if (iequals(tok, "endsolid")) {
      in.skip_line();
      if (!in.next(tok)) break;
      // Several solids may follow one another.
      if (!iequals(tok, "solid"))
        throw InputError(name, "expected 'solid' or the end after 'endsolid', found " + quote(tok),
                         in.line());
      in.skip_line();
      continue;
    }
    if (!iequals(tok, "facet"))
      throw InputError(name, "expected 'facet' or 'endsolid', found " + quote(tok), in.line());
    expect("normal");
    for (int k = 0; k < 3; ++k) read_number("normal");  // recomputed from the corners downstream
    expect("outer");
    expect("loop");
    loop.clear();
    for (;;) {
      if (!in.next(tok)) throw InputError(name, "file ends inside a facet", in.line());
      if (iequals(tok, "endloop")) break;
      if (!iequals(tok, "vertex"))
        throw InputError(name, "expected 'vertex' or 'endloop', found " + quote(tok), in.line());
      Vec3 p;
      for (int k = 0; k < 3; ++k) p[k] = read_number("vertex");
      if (static_cast<long>(mesh.V.size()) >= kMaxElements)
        throw InputError(name, "too many vertices", in.line());
      loop.push_back(merger.index(p));
    }
    if (loop.size() < 3)
      throw InputError(
          name, "facet with " + std::to_string(loop.size()) + " vertices (at least 3 needed)",
          in.line());
    expect("endfacet");
    for (size_t k = 1; k + 1 < loop.size(); ++k) mesh.F.push_back({loop[0], loop[k], loop[k + 1]});
  }
  return finish_mesh(std::move(mesh), name);
}

Mesh parse_stl(std::string_view data, const std::string& name) {
  // A binary STL's 80-byte header may itself start with "solid", so the size decides: 84 bytes
  // of header and count, then 50 per triangle.
  if (data.size() >= 84) {
    uint32_t count;
    std::memcpy(&count, data.data() + 80, sizeof count);
    const uint64_t expected = 84 + 50 * static_cast<uint64_t>(count);
    if (expected == data.size()) return parse_stl_binary(data, count, name);
    std::string_view start = strip_bom(data);
    start.remove_prefix(std::min(start.find_first_not_of(" \t\r\n"), start.size()));
    const bool text = first_control(data) == data.size();
    if (!(iequals(start.substr(0, 5), "solid") && text))
      throw InputError(name, "binary STL declares " + std::to_string(count) + " triangles (" +
                                 std::to_string(expected) + " bytes) but the file has " +
                                 std::to_string(data.size()) + " bytes");
    return parse_stl_ascii(data, name);
  }
  std::string_view start = strip_bom(data);
  start.remove_prefix(std::min(start.find_first_not_of(" \t\r\n"), start.size()));
  if (!iequals(start.substr(0, 5), "solid"))
    throw InputError(name, "not an STL file: " + std::to_string(data.size()) +
                               " bytes, too short for binary and not starting with 'solid'");
  reject_binary(data, name, "STL");
  return parse_stl_ascii(data, name);
}

// ---------------------------------------------------------------------------------------------
// Writing

void append_real(std::string& out, double v) {
  char buf[32];
  auto result = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, result.ptr);
}

void check_writable(const Mesh& mesh) {
  const long nv = static_cast<long>(mesh.V.size());
  for (size_t i = 0; i < mesh.V.size(); ++i) {
    if (!mesh.V[i].allFinite())
      throw Error("cannot write vertex " + std::to_string(i) + ": non-finite coordinate");
  }
  for (size_t f = 0; f < mesh.F.size(); ++f) {
    for (int v : mesh.F[f]) {
      if (v < 0 || v >= nv)
        throw Error("cannot write face " + std::to_string(f) + ": vertex index " +
                    std::to_string(v) + " out of range");
    }
  }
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

std::string extension_of(const std::string& path) {
  return lower(fs::path(path).extension().string());
}

std::string system_error_text(int error) { return std::strerror(error); }

// The whole file in one buffer: sized from fstat and filled by read(), with no copy through a
// stream buffer and no zeroing. It may still grow if the file grows while it is read.
struct FileBytes {
  std::unique_ptr<char[]> data;
  size_t size = 0;
};

FileBytes read_file_bytes(const std::string& path) {
  struct Descriptor {
    int fd;
    ~Descriptor() {
      if (fd >= 0) ::close(fd);
    }
  } file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) throw InputError(path, "cannot open: " + system_error_text(errno));
  struct stat info;
  if (::fstat(file.fd, &info) != 0)
    throw InputError(path, "cannot read: " + system_error_text(errno));
  // One byte more than the size, so that the read which finds the end needs no second buffer.
  size_t capacity = static_cast<size_t>(std::max<off_t>(info.st_size, 0)) + 1;
  FileBytes bytes;
  bytes.data.reset(new char[capacity]);
  back_at_once(bytes.data.get(), capacity);
  for (;;) {
    if (bytes.size == capacity) {
      capacity *= 2;
      std::unique_ptr<char[]> larger(new char[capacity]);
      std::memcpy(larger.get(), bytes.data.get(), bytes.size);
      bytes.data = std::move(larger);
    }
    const ssize_t n = ::read(file.fd, bytes.data.get() + bytes.size, capacity - bytes.size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, "cannot read: " + system_error_text(errno));
    }
    if (n == 0) break;
    bytes.size += static_cast<size_t>(n);
  }
  return bytes;
}

// parse_mesh on text that need not be a std::string.
Mesh parse_mesh_text(std::string_view data, const std::string& format, const std::string& name) {
  const std::string f = lower(format);
  if (f != "obj" && f != "off" && f != "stl")
    throw OptionError("unknown mesh format '" + format + "' (allowed: obj, off, stl)");
  if (data.empty()) throw InputError(name, "file is empty");
  if (f == "obj") return parse_obj(data, name);
  if (f == "off") return parse_off(data, name);
  return parse_stl(data, name);
}

}  // namespace

Mesh parse_mesh(const std::string& data, const std::string& format, const std::string& name) {
  return parse_mesh_text(data, format, name);
}

Mesh read_mesh(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) throw InputError(path, "file does not exist");
  if (status.type() == fs::file_type::none)
    throw InputError(path, "cannot access: " + ec.message());
  if (fs::is_directory(status)) throw InputError(path, "is a directory, not a mesh file");
  // A FIFO or a device could block or never end.
  if (!fs::is_regular_file(status)) throw InputError(path, "is not a regular file");
  const std::string ext = extension_of(path);
  if (ext != ".obj" && ext != ".off" && ext != ".stl")
    throw InputError(path, "unknown mesh extension '" + fs::path(path).extension().string() +
                               "' (allowed: .obj, .off, .stl)");
  const FileBytes bytes = read_file_bytes(path);
  return parse_mesh_text(std::string_view(bytes.data.get(), bytes.size), ext.substr(1), path);
}

std::string format_mesh(const Mesh& mesh, const std::string& format) {
  const std::string f = lower(format);
  if (f != "obj" && f != "off")
    throw OptionError("cannot write '" + format + "' meshes (allowed: obj, off)");
  check_writable(mesh);
  return f == "obj" ? format_obj(mesh) : format_off(mesh);
}

void write_mesh(const std::string& path, const Mesh& mesh) {
  const std::string ext = extension_of(path);
  if (ext != ".obj" && ext != ".off")
    throw OptionError(path + ": cannot write '" + fs::path(path).extension().string() +
                      "' meshes (allowed extensions: .obj, .off)");
  std::string text;
  try {
    text = format_mesh(mesh, ext.substr(1));
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  write_file_atomic(path, text);
}

void write_file_atomic(const std::string& path, const std::string& contents) {
  const fs::path target(path);
  if (target.filename().empty()) throw IoError(path, "is not a file name");
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw IoError(path,
                  fs::exists(folder, ec) ? "parent is not a folder" : "folder does not exist");
  }
  if (fs::is_directory(target, ec)) throw IoError(path, "is a directory");

  // Same folder, so the rename stays on one file system and is atomic. Hidden, and the name is
  // cut so that the temporary's name stays within NAME_MAX.
  std::string stem = target.filename().string().substr(0, 200);
  std::string pattern = (folder / ("." + stem + ".tmp.XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0)
    throw IoError(path,
                  "cannot create a temporary file in its folder: " + system_error_text(errno));
  const std::string temp = pattern;
  auto fail = [&](const std::string& what, int error) {
    ::unlink(temp.c_str());
    throw IoError(path, what + ": " + system_error_text(error));
  };

  // mkstemp creates 0600; keep the mode of the file being replaced, else the usual 0644.
  struct stat existing;
  const mode_t mode = ::stat(path.c_str(), &existing) == 0 ? (existing.st_mode & 07777) : 0644;
  if (::fchmod(fd, mode) != 0) {
    int e = errno;
    ::close(fd);
    fail("cannot set permissions", e);
  }
  size_t done = 0;
  while (done < contents.size()) {
    ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      int e = errno;
      ::close(fd);
      fail("cannot write", e);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    int e = errno;
    ::close(fd);
    fail("cannot flush to disk", e);
  }
  if (::close(fd) != 0) fail("cannot close", errno);
  if (::rename(temp.c_str(), path.c_str()) != 0) fail("cannot replace", errno);
  // Make the rename itself durable; failing here leaves a correct file, so it is not an error.
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace autocage
