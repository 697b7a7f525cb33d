// STL reader, binary and ASCII.
//
// A binary STL is 84 bytes of header and count, then 50 per triangle: the size decides which
// one a file is (an 80-byte binary header may itself start with "solid"). STL has no indices:
// identical positions are merged in order of first appearance.
#include "core/stl_io.h"

#include <cstdint>
#include <cstring>
#include <vector>

#include "core/errors.h"
#include "core/io_common.h"
#include "core/text_scan.h"

namespace autocage {

using namespace text;

namespace {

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

}  // namespace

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

}  // namespace autocage
