// Stanford PLY reader and writer.
//
// The header is read line by line into elements and their properties. Nothing is sized by its
// counts until the data is known to be large enough for them: each element's smallest encoding
// (its scalars and list counts in binary, two characters per value in ASCII) times its count,
// summed, must fit in the bytes after the header. Then every element is read in order: the vertex
// element's x, y, z and the face element's index list are kept, everything else is walked over
// (binary) or checked to be numbers of its type (ASCII). Binary data is read where it lies, with
// a byte swap when the file's order is not the host's. A float property read from ASCII is rounded
// to float, as a binary file would hold it, so that both encodings of one mesh read alike.
//
// The rest is as strict as the other readers: indices in range, finite coordinates, at least three
// corners and no vertex twice in a polygon (io_common's find_repeated_corner), each ASCII
// element on a line of its own with nothing left over, and no bytes after the last element.
#include "core/ply_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "core/errors.h"
#include "core/io_common.h"
#include "core/text_scan.h"

namespace autocage {

using namespace text;

namespace {

enum class PlyType : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct TypeName {
  const char* name;
  PlyType type;
};
constexpr TypeName kTypeNames[] = {
    {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
    {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
    {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
    {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
    {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
    {"float64", PlyType::Float64}};

size_t size_of(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
  }
  return 0;
}

bool is_integer(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

const char* name_of(PlyType t) {
  for (const TypeName& n : kTypeNames) {
    if (n.type == t) return n.name;
  }
  return "?";
}

// What a property is read for.
enum class Use : uint8_t { Skip, X, Y, Z, Corners };

struct Property {
  std::string name;
  PlyType type = PlyType::Float32;  // of the value, or of a list's items
  bool list = false;
  PlyType count_type = PlyType::UInt8;  // of a list's count
  Use use = Use::Skip;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
  long line = 0;  // where it is declared
};

struct Header {
  PlyEncoding encoding = PlyEncoding::Ascii;
  std::vector<Element> elements;
  int vertex = -1, face = -1;  // the elements that hold the mesh
  size_t body = 0;             // where the data starts, right after "end_header"'s line
  long lines = 0;              // in the header
};

// ---------------------------------------------------------------------------------------------
// Header

PlyType parse_type(std::string_view token, const std::string& name, long line) {
  for (const TypeName& n : kTypeNames) {
    if (token == n.name) return n.type;
  }
  throw InputError(name, "unknown property type " + quote(token), line);
}

uint64_t parse_count(std::string_view token, const std::string& name, long line) {
  uint64_t count = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), count);
  if (ec != std::errc() || end != token.data() + token.size())
    throw InputError(name, "element count " + quote(token) + " is not a count", line);
  return count;
}

void add_property(Element& element, Property property, const std::string& name, long line) {
  for (const Property& p : element.properties) {
    if (p.name == property.name)
      throw InputError(name, "element '" + element.name + "' has two properties " + quote(p.name),
                       line);
  }
  element.properties.push_back(std::move(property));
}

// Which properties of the vertex and face elements hold the mesh; InputError if one is missing
// or of a type that cannot hold it.
void assign_uses(Header& h, const std::string& name) {
  if (h.vertex < 0) throw InputError(name, "no 'vertex' element");
  Element& vertex = h.elements[h.vertex];
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    Property* found = nullptr;
    for (Property& p : vertex.properties) {
      if (p.name == axes[k]) found = &p;
    }
    if (!found)
      throw InputError(name, std::string("'vertex' element has no '") + axes[k] + "' property",
                       vertex.line);
    if (found->list)
      throw InputError(name, std::string("vertex coordinate '") + axes[k] + "' is a list",
                       vertex.line);
    found->use = static_cast<Use>(static_cast<int>(Use::X) + k);
  }
  if (h.face < 0) return;  // finish_mesh names the problem
  Element& face = h.elements[h.face];
  Property* corners = nullptr;
  for (Property& p : face.properties) {
    if (p.name != "vertex_indices" && p.name != "vertex_index") continue;
    if (corners)
      throw InputError(name, "'face' element has both 'vertex_indices' and 'vertex_index'",
                       face.line);
    corners = &p;
  }
  if (!corners) throw InputError(name, "'face' element has no 'vertex_indices' list", face.line);
  if (!corners->list)
    throw InputError(name, "face property '" + corners->name + "' is not a list", face.line);
  if (!is_integer(corners->type))
    throw InputError(
        name,
        "face indices are of type " + std::string(name_of(corners->type)) + ", not an integer type",
        face.line);
  corners->use = Use::Corners;
}

Header read_header(std::string_view data, const std::string& name) {
  Header h;
  bool have_format = false;
  size_t pos = 0;
  long line = 0;
  std::vector<std::string_view> tokens;
  for (;;) {
    if (pos >= data.size()) throw InputError(name, "header ends without 'end_header'", line);
    // Lines end at '\n', a '\r' before it dropped: a binary body starts right after the one that
    // holds "end_header".
    size_t eol = data.find('\n', pos);
    if (eol == std::string_view::npos) eol = data.size();
    std::string_view text = data.substr(pos, eol - pos);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    pos = std::min(eol + 1, data.size());
    ++line;
    if (first_control(text) != text.size())
      throw InputError(name,
                       line == 1 ? "not a PLY file: binary data where 'ply' should be"
                                 : "binary data in the PLY header",
                       line);
    split(text, " \t", tokens);
    if (line == 1) {
      if (tokens.size() != 1 || tokens[0] != "ply")
        throw InputError(name, "not a PLY file: starts with " + quote(text), line);
      continue;
    }
    if (tokens.empty()) continue;
    const std::string_view keyword = tokens[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      if (tokens.size() != 1) throw InputError(name, "text after 'end_header'", line);
      break;
    }
    if (keyword == "format") {
      if (have_format) throw InputError(name, "a second 'format' line", line);
      if (tokens.size() != 3) throw InputError(name, "expected 'format ENCODING 1.0'", line);
      if (tokens[1] == "ascii") {
        h.encoding = PlyEncoding::Ascii;
      } else if (tokens[1] == "binary_little_endian") {
        h.encoding = PlyEncoding::BinaryLittleEndian;
      } else if (tokens[1] == "binary_big_endian") {
        h.encoding = PlyEncoding::BinaryBigEndian;
      } else {
        throw InputError(name, "unknown PLY format " + quote(tokens[1]), line);
      }
      if (tokens[2] != "1.0" && tokens[2] != "1")
        throw InputError(name, "unknown PLY version " + quote(tokens[2]), line);
      have_format = true;
    } else if (keyword == "element") {
      if (tokens.size() != 3) throw InputError(name, "expected 'element NAME COUNT'", line);
      Element e;
      e.name = std::string(tokens[1]);
      e.count = parse_count(tokens[2], name, line);
      e.line = line;
      for (const Element& other : h.elements) {
        if (other.name == e.name) throw InputError(name, "a second element " + quote(e.name), line);
      }
      if (e.name == "vertex") h.vertex = static_cast<int>(h.elements.size());
      if (e.name == "face") h.face = static_cast<int>(h.elements.size());
      h.elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (h.elements.empty()) throw InputError(name, "a property before any element", line);
      Property p;
      if (tokens.size() >= 2 && tokens[1] == "list") {
        if (tokens.size() != 5)
          throw InputError(name, "expected 'property list COUNT_TYPE ITEM_TYPE NAME'", line);
        p.list = true;
        p.count_type = parse_type(tokens[2], name, line);
        if (!is_integer(p.count_type))
          throw InputError(name, "list count type " + quote(tokens[2]) + " is not an integer type",
                           line);
        p.type = parse_type(tokens[3], name, line);
        p.name = std::string(tokens[4]);
      } else {
        if (tokens.size() != 3) throw InputError(name, "expected 'property TYPE NAME'", line);
        p.type = parse_type(tokens[1], name, line);
        p.name = std::string(tokens[2]);
      }
      add_property(h.elements.back(), std::move(p), name, line);
    } else {
      throw InputError(name, "unknown header line " + quote(text), line);
    }
  }
  if (!have_format) throw InputError(name, "no 'format' line in the header", line);
  h.body = pos;
  h.lines = line;
  return h;
}

// The fewest bytes one instance of `e` can take.
uint64_t smallest_instance(const Element& e, PlyEncoding encoding) {
  uint64_t bytes = 0;
  for (const Property& p : e.properties) {
    if (encoding == PlyEncoding::Ascii)
      bytes += 2;  // a digit and a separator
    else
      bytes += size_of(p.list ? p.count_type : p.type);
  }
  return bytes;
}

// InputError unless the data after the header could hold what the header declares.
void check_counts(const Header& h, size_t body_bytes, const std::string& name) {
  uint64_t needed = 0;
  for (const Element& e : h.elements) {
    if (e.count == 0) continue;
    if (e.properties.empty())
      throw InputError(name, "element " + quote(e.name) + " has no properties", e.line);
    const uint64_t each = smallest_instance(e, h.encoding);
    if (e.count > (body_bytes - std::min<uint64_t>(needed, body_bytes)) / each)
      throw InputError(name,
                       "header declares " + std::to_string(e.count) + " " + e.name +
                           " elements, more than the " + std::to_string(body_bytes) +
                           " bytes of data can hold",
                       e.line);
    needed += e.count * each;
  }
  if (h.vertex >= 0 && h.elements[h.vertex].count > static_cast<uint64_t>(kMaxElements))
    throw InputError(name, "too many vertices", h.elements[h.vertex].line);
  if (h.face >= 0 && h.elements[h.face].count > static_cast<uint64_t>(kMaxElements))
    throw InputError(name, "too many faces", h.elements[h.face].line);
}

// ---------------------------------------------------------------------------------------------
// Building the mesh

std::string instance_name(const Element& e, uint64_t i) {
  return e.name + " " + std::to_string(i + 1) + " of " + std::to_string(e.count);
}

// Where a problem is: the line in ASCII data, the element's number in binary data.
struct Place {
  const Element& element;
  uint64_t instance;
  long line;  // 0 in binary data

  InputError error(const std::string& name, const std::string& problem) const {
    return line > 0 ? InputError(name, problem, line)
                    : InputError(name, instance_name(element, instance) + ": " + problem);
  }
};

// The faces read into a mesh of `nv` vertices.
struct FaceSink {
  Mesh& mesh;
  long nv;
  const std::string& name;

  int index(int64_t i, const Place& at) const {
    if (i < 0 || i >= nv)
      throw at.error(name, "vertex index " + std::to_string(i) + " out of range [0, " +
                               std::to_string(nv) + ")");
    return static_cast<int>(i);
  }
  // Appends the triangles of a face whose corners index() has checked.
  void add(const std::vector<int>& corners, const Place& at) {
    if (corners.size() < 3)
      throw at.error(
          name, "face with " + std::to_string(corners.size()) + " vertices (at least 3 needed)");
    if (corners.size() > 3) {
      const RepeatedCorner repeat = find_repeated_corner(corners.data(), corners.size());
      if (repeat.found())
        throw at.error(name, repeated_corner_problem(repeat, corners[repeat.first]));
    }
    for (size_t k = 1; k + 1 < corners.size(); ++k)
      mesh.F.push_back({corners[0], corners[k], corners[k + 1]});
  }
};

// ---------------------------------------------------------------------------------------------
// ASCII body

struct PlySyntax {
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
  static bool ends_token(char c) { return is_space(c) || is_eol(c); }
};

class AsciiBody {
 public:
  AsciiBody(std::string_view data, const Header& h, const std::string& name)
      : in_(data, h.body, h.lines), name_(name) {}

  // Moves to the next line with a value, for instance i of element e; InputError at the end of
  // the file.
  void next_line(const Element& e, uint64_t i) {
    if (started_) in_.end_line();
    started_ = true;
    while (in_.begin_line()) {
      in_.skip_spaces<PlySyntax>();
      if (!in_.at_token_end<PlySyntax>()) return;
      in_.end_line();
    }
    throw InputError(name_,
                     "file ends after " + std::to_string(i) + " of " + std::to_string(e.count) +
                         " " + e.name + " elements",
                     in_.number);
  }
  // The line's next value as a double and, for integer types, exactly.
  void value(PlyType type, double& real, int64_t& integer, const Element& e) {
    in_.skip_spaces<PlySyntax>();
    if (in_.at_token_end<PlySyntax>())
      throw InputError(name_, "too few values for a " + e.name + " element", in_.number);
    const char* first = in_.p;
    while (!in_.at_token_end<PlySyntax>()) ++in_.p;
    const std::string_view token(first, static_cast<size_t>(in_.p - first));
    if (is_integer(type)) {
      integer = parse_ascii_integer(token, type);
      real = static_cast<double>(integer);
      return;
    }
    switch (parse_real(token, real)) {
      case Number::NotANumber:
        throw InputError(name_, "value " + quote(token) + " is not a number", in_.number);
      case Number::OutOfRange:
        throw InputError(name_, "value " + quote(token) + " is out of range", in_.number);
      case Number::Ok:
        break;
    }
    if (type == PlyType::Float32) {
      if (std::isfinite(real) && std::fabs(real) > std::numeric_limits<float>::max())
        throw InputError(name_, "value " + quote(token) + " is out of range for float", in_.number);
      real = static_cast<float>(real);
    }
  }
  // InputError if the line holds more than the element.
  void end_instance(const Element& e) {
    in_.skip_spaces<PlySyntax>();
    if (!in_.at_token_end<PlySyntax>())
      throw InputError(name_, "more values than a " + e.name + " element has", in_.number);
  }
  // InputError if anything but blanks follows the last element.
  void end() {
    if (started_) in_.end_line();
    while (in_.begin_line()) {
      in_.skip_spaces<PlySyntax>();
      if (!in_.at_token_end<PlySyntax>())
        throw InputError(name_, "data after the last element", in_.number);
      in_.end_line();
    }
  }
  long line() const { return in_.number; }

 private:
  int64_t parse_ascii_integer(std::string_view token, PlyType type) const {
    const char* begin = token.data();
    const char* end = begin + token.size();
    if (*begin == '+' && end - begin > 1 && begin[1] != '-') ++begin;
    long long v = 0;
    const auto [stop, ec] = std::from_chars(begin, end, v);
    if (stop != end)
      throw InputError(name_, "value " + quote(token) + " is not an integer", line());
    long long lo = 0, hi = 0;
    switch (type) {
      case PlyType::Int8:
        lo = -128, hi = 127;
        break;
      case PlyType::UInt8:
        hi = 255;
        break;
      case PlyType::Int16:
        lo = -32768, hi = 32767;
        break;
      case PlyType::UInt16:
        hi = 65535;
        break;
      case PlyType::Int32:
        lo = std::numeric_limits<int32_t>::min(), hi = std::numeric_limits<int32_t>::max();
        break;
      default:
        hi = std::numeric_limits<uint32_t>::max();
        break;
    }
    if (ec != std::errc() || v < lo || v > hi)
      throw InputError(name_, "value " + quote(token) + " is out of range for " + name_of(type),
                       line());
    return v;
  }

  LineCursor in_;
  const std::string& name_;
  bool started_ = false;  // a line has been begun
};

void read_ascii(std::string_view data, const Header& h, Mesh& mesh, const std::string& name) {
  AsciiBody body(data, h, name);
  FaceSink faces{mesh, static_cast<long>(h.vertex >= 0 ? h.elements[h.vertex].count : 0), name};
  std::vector<int> corners;
  double real = 0;
  int64_t integer = 0;
  for (const Element& e : h.elements) {
    const bool is_vertex = static_cast<int>(&e - h.elements.data()) == h.vertex;
    for (uint64_t i = 0; i < e.count; ++i) {
      body.next_line(e, i);
      Vec3 p = Vec3::Zero();
      for (const Property& prop : e.properties) {
        if (!prop.list) {
          body.value(prop.type, real, integer, e);
          if (prop.use >= Use::X && prop.use <= Use::Z) {
            if (!std::isfinite(real))
              throw InputError(name, "coordinate " + prop.name + " is not finite", body.line());
            p[static_cast<int>(prop.use) - static_cast<int>(Use::X)] = real;
          }
          continue;
        }
        body.value(prop.count_type, real, integer, e);
        const Place at{e, i, body.line()};
        if (integer < 0) throw at.error(name, "list " + quote(prop.name) + " has a negative count");
        const int64_t n = integer;
        if (prop.use == Use::Corners) corners.clear();
        for (int64_t k = 0; k < n; ++k) {
          body.value(prop.type, real, integer, e);
          if (prop.use == Use::Corners) corners.push_back(faces.index(integer, at));
        }
        if (prop.use == Use::Corners) faces.add(corners, at);
      }
      body.end_instance(e);
      if (is_vertex) mesh.V.push_back(p);
    }
  }
  body.end();
}

// ---------------------------------------------------------------------------------------------
// Binary body

constexpr bool kHostLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

template <class T>
T load(const char* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof v);
  if (!swap) return v;
  if constexpr (sizeof(T) == 2) {
    return static_cast<T>(__builtin_bswap16(static_cast<uint16_t>(v)));
  } else if constexpr (sizeof(T) == 4) {
    return static_cast<T>(__builtin_bswap32(static_cast<uint32_t>(v)));
  } else {
    return static_cast<T>(__builtin_bswap64(static_cast<uint64_t>(v)));
  }
}

int64_t load_integer(const char* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::Int8:
      return static_cast<int8_t>(*p);
    case PlyType::UInt8:
      return static_cast<uint8_t>(*p);
    case PlyType::Int16:
      return static_cast<int16_t>(load<uint16_t>(p, swap));
    case PlyType::UInt16:
      return load<uint16_t>(p, swap);
    case PlyType::Int32:
      return static_cast<int32_t>(load<uint32_t>(p, swap));
    default:
      return load<uint32_t>(p, swap);
  }
}

double load_real(const char* p, PlyType t, bool swap) {
  if (t == PlyType::Float32) {
    const uint32_t bits = load<uint32_t>(p, swap);
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  if (t == PlyType::Float64) {
    const uint64_t bits = load<uint64_t>(p, swap);
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  return static_cast<double>(load_integer(p, t, swap));
}

// Reads the binary data of element `e` at p, moving p past it: its instances' positions into the
// mesh if `e` is the vertex element, its faces if it holds the corner list.
class BinaryBody {
 public:
  BinaryBody(std::string_view data, const Header& h, Mesh& mesh, const std::string& name)
      : p_(data.data() + h.body),
        end_(data.data() + data.size()),
        swap_((h.encoding == PlyEncoding::BinaryLittleEndian) != kHostLittleEndian),
        mesh_(mesh),
        faces_{mesh, static_cast<long>(h.elements[h.vertex].count), name},
        name_(name) {}

  void read(const Element& e, bool is_vertex) {
    if (e.count == 0) return;  // it may have no properties
    bool lists = false;
    for (const Property& prop : e.properties) lists = lists || prop.list;
    if (!lists)
      read_fixed(e, is_vertex);
    else if (!read_triangle_lists(e))
      read_instances(e, is_vertex);
  }
  // InputError if bytes are left after the last element.
  void end() const {
    if (p_ != end_)
      throw InputError(name_, std::to_string(end_ - p_) + " bytes after the last element");
  }

 private:
  InputError short_of(const Element& e, uint64_t i) const {
    return InputError(name_, "file ends inside " + instance_name(e, i));
  }

  // An element of scalars only: every instance the same size, read by offset.
  void read_fixed(const Element& e, bool is_vertex) {
    size_t stride = 0;
    size_t offset[3] = {0, 0, 0};
    PlyType type[3] = {PlyType::Float32, PlyType::Float32, PlyType::Float32};
    for (const Property& prop : e.properties) {
      if (prop.use >= Use::X && prop.use <= Use::Z) {
        const int k = static_cast<int>(prop.use) - static_cast<int>(Use::X);
        offset[k] = stride;
        type[k] = prop.type;
      }
      stride += size_of(prop.type);
    }
    const uint64_t available = static_cast<uint64_t>(end_ - p_) / stride;
    if (available < e.count) throw short_of(e, available);
    if (is_vertex) {
      for (uint64_t i = 0; i < e.count; ++i) {
        const char* at = p_ + i * stride;
        const Vec3 xyz(load_real(at + offset[0], type[0], swap_),
                       load_real(at + offset[1], type[1], swap_),
                       load_real(at + offset[2], type[2], swap_));
        if (!xyz.allFinite()) throw Place{e, i, 0}.error(name_, "a coordinate is not finite");
        mesh_.V.push_back(xyz);
      }
    }
    p_ += e.count * stride;
  }

  // The face element as most files hold it, nothing but a list of 32-bit indices with a uchar
  // count, read while every face is a triangle; false, with nothing read, if the element is not
  // such. At the first face that is not a triangle, the rest is left to read_instances.
  bool read_triangle_lists(const Element& e) {
    if (e.properties.size() != 1) return false;
    const Property& prop = e.properties[0];
    if (prop.use != Use::Corners || prop.count_type != PlyType::UInt8 ||
        (prop.type != PlyType::Int32 && prop.type != PlyType::UInt32))
      return false;
    const uint32_t nv = static_cast<uint32_t>(faces_.nv);
    uint64_t i = 0;
    for (; i < e.count && end_ - p_ >= 13 && *p_ == 3; ++i, p_ += 13) {
      // As unsigned, a negative int32 index is beyond any vertex count too.
      const uint32_t v[3] = {load<uint32_t>(p_ + 1, swap_), load<uint32_t>(p_ + 5, swap_),
                             load<uint32_t>(p_ + 9, swap_)};
      if (v[0] >= nv || v[1] >= nv || v[2] >= nv) break;
      mesh_.F.push_back({static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2])});
    }
    if (i < e.count) read_instances(e, false, i);
    return true;
  }

  // An element with lists, walked instance by instance from instance `first`.
  void read_instances(const Element& e, bool is_vertex, uint64_t first = 0) {
    for (uint64_t i = first; i < e.count; ++i) {
      Vec3 xyz = Vec3::Zero();
      for (const Property& prop : e.properties) {
        if (!prop.list) {
          const size_t size = size_of(prop.type);
          if (static_cast<size_t>(end_ - p_) < size) throw short_of(e, i);
          if (prop.use != Use::Skip)
            xyz[static_cast<int>(prop.use) - static_cast<int>(Use::X)] =
                load_real(p_, prop.type, swap_);
          p_ += size;
          continue;
        }
        const size_t count_size = size_of(prop.count_type);
        if (static_cast<size_t>(end_ - p_) < count_size) throw short_of(e, i);
        const int64_t n = load_integer(p_, prop.count_type, swap_);
        p_ += count_size;
        if (n < 0)
          throw Place{e, i, 0}.error(name_, "list " + quote(prop.name) + " has a negative count");
        const size_t item = size_of(prop.type);
        if (static_cast<uint64_t>(end_ - p_) / item < static_cast<uint64_t>(n))
          throw short_of(e, i);
        if (prop.use == Use::Corners) read_face(p_, static_cast<size_t>(n), prop.type, e, i);
        p_ += static_cast<size_t>(n) * item;
      }
      if (is_vertex) {
        if (!xyz.allFinite()) throw Place{e, i, 0}.error(name_, "a coordinate is not finite");
        mesh_.V.push_back(xyz);
      }
    }
  }

  // The face of the `n` indices of `type` at `at`.
  void read_face(const char* at, size_t n, PlyType type, const Element& e, uint64_t i) {
    const size_t item = size_of(type);
    auto corner = [&](size_t k) {
      const int64_t v = load_integer(at + k * item, type, swap_);
      return v >= 0 && v < faces_.nv ? static_cast<int>(v) : faces_.index(v, Place{e, i, 0});
    };
    if (n == 3) {
      const Tri t = {corner(0), corner(1), corner(2)};
      mesh_.F.push_back(t);
      return;
    }
    corners_.resize(n);
    for (size_t k = 0; k < n; ++k) corners_[k] = corner(k);
    faces_.add(corners_, Place{e, i, 0});
  }

  const char* p_;
  const char* const end_;
  const bool swap_;
  Mesh& mesh_;
  FaceSink faces_;
  const std::string& name_;
  std::vector<int> corners_;
};

void read_binary(std::string_view data, const Header& h, Mesh& mesh, const std::string& name) {
  BinaryBody body(data, h, mesh, name);
  for (size_t e = 0; e < h.elements.size(); ++e)
    body.read(h.elements[e], static_cast<int>(e) == h.vertex);
  body.end();
}

// ---------------------------------------------------------------------------------------------
// Writing

template <class T>
void append_binary(std::string& out, T v, bool swap) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof v);
  if (swap) std::reverse(bytes, bytes + sizeof bytes);
  out.append(bytes, sizeof bytes);
}

}  // namespace

Mesh parse_ply(std::string_view data, const std::string& name) {
  Header h = read_header(data, name);
  assign_uses(h, name);
  check_counts(h, data.size() - h.body, name);
  Mesh mesh;
  // check_counts has vouched for the counts: at most a few times the file's size.
  reserve_backed(mesh.V, h.elements[h.vertex].count, h.elements[h.vertex].count);
  if (h.face >= 0) reserve_backed(mesh.F, h.elements[h.face].count, h.elements[h.face].count);
  if (h.encoding == PlyEncoding::Ascii) {
    reject_binary(data, name, "PLY");
    read_ascii(data, h, mesh, name);
  } else {
    read_binary(data, h, mesh, name);
  }
  return finish_mesh(std::move(mesh), name);
}

std::string format_ply(const Mesh& mesh, PlyEncoding encoding) {
  std::string out = "ply\nformat ";
  out += encoding == PlyEncoding::Ascii                ? "ascii"
         : encoding == PlyEncoding::BinaryLittleEndian ? "binary_little_endian"
                                                       : "binary_big_endian";
  out += " 1.0\ncomment written by autocage\nelement vertex " + std::to_string(mesh.V.size()) +
         "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
         std::to_string(mesh.F.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  if (encoding == PlyEncoding::Ascii) {
    out.reserve(out.size() + mesh.V.size() * 48 + mesh.F.size() * 24);
    for (const Vec3& p : mesh.V) {
      for (int k = 0; k < 3; ++k) {
        append_real(out, p[k]);
        out += k < 2 ? ' ' : '\n';
      }
    }
    for (const Tri& t : mesh.F) {
      out += '3';
      for (int v : t) (out += ' ') += std::to_string(v);
      out += '\n';
    }
    return out;
  }
  const bool swap = (encoding == PlyEncoding::BinaryLittleEndian) != kHostLittleEndian;
  out.reserve(out.size() + mesh.V.size() * 24 + mesh.F.size() * 13);
  for (const Vec3& p : mesh.V) {
    for (int k = 0; k < 3; ++k) append_binary(out, p[k], swap);
  }
  for (const Tri& t : mesh.F) {
    out += '\3';
    for (int v : t) append_binary(out, static_cast<int32_t>(v), swap);
  }
  return out;
}

}  // namespace autocage
