// The PLY reader and writer: exact round trips in every encoding, every numeric type PLY has for
// coordinates, counts and indices, the properties and elements it skips, polygons cut as OFF cuts
// them, and one-line errors (with the line, in the header and ASCII data) for malformed files.
#include "core/ply_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/mesh_io.h"

namespace autocage {
namespace {

void expect_identical(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.V.size(), b.V.size());
  for (size_t i = 0; i < a.V.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(std::memcmp(&a.V[i][k], &b.V[i][k], sizeof(double)), 0)
          << "vertex " << i << " axis " << k << ": " << a.V[i][k] << " vs " << b.V[i][k];
  }
  EXPECT_EQ(a.F, b.F);
}

// Coordinates no shortcut brings back exactly.
Mesh awkward_tetrahedron() {
  Mesh m;
  m.V = {Vec3(0.1, 0.2, 0.30000000000000004), Vec3(1.0 / 3.0, -2.0 / 7.0, 1e-300),
         Vec3(5e-324, 1.7976931348623157e308, -0.0), Vec3(123456789.123456789, -1e-17, 2.5)};
  m.F = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

constexpr PlyEncoding kEncodings[] = {PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian,
                                      PlyEncoding::BinaryBigEndian};

const char* encoding_name(PlyEncoding e) {
  return e == PlyEncoding::Ascii                ? "ascii"
         : e == PlyEncoding::BinaryLittleEndian ? "binary_little_endian"
                                                : "binary_big_endian";
}

// A PLY file written value by value in any encoding, for headers the writer never makes.
class PlyFile {
 public:
  PlyFile(PlyEncoding encoding, const std::string& header_lines) : encoding_(encoding) {
    text_ = std::string("ply\nformat ") + encoding_name(encoding) + " 1.0\n" + header_lines +
            "end_header\n";
  }
  // One value of PLY type `type`; in ASCII, separated by a space from the one before.
  PlyFile& value(const std::string& type, double v) {
    if (encoding_ == PlyEncoding::Ascii) {
      if (!text_.empty() && text_.back() != '\n') text_ += ' ';
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      text_ += buf;
      return *this;
    }
    if (type == "char") put(static_cast<int8_t>(v));
    if (type == "uchar") put(static_cast<uint8_t>(v));
    if (type == "short") put(static_cast<int16_t>(v));
    if (type == "ushort") put(static_cast<uint16_t>(v));
    if (type == "int") put(static_cast<int32_t>(v));
    if (type == "uint") put(static_cast<uint32_t>(v));
    if (type == "float") put(static_cast<float>(v));
    if (type == "double") put(v);
    return *this;
  }
  // Ends an element's line (ASCII only).
  PlyFile& end() {
    if (encoding_ == PlyEncoding::Ascii) text_ += '\n';
    return *this;
  }
  const std::string& str() const { return text_; }

 private:
  template <class T>
  void put(T v) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof v);
    if (encoding_ == PlyEncoding::BinaryBigEndian) std::reverse(bytes, bytes + sizeof bytes);
    text_.append(bytes, sizeof bytes);
  }
  PlyEncoding encoding_;
  std::string text_;
};

TEST(PlyIo, RoundTripsExactlyInEveryEncoding) {
  const Mesh m = awkward_tetrahedron();
  for (PlyEncoding e : kEncodings) {
    SCOPED_TRACE(encoding_name(e));
    expect_identical(parse_ply(format_ply(m, e), "t.ply"), m);
  }
  // format_mesh and parse_mesh speak PLY as binary little-endian.
  const std::string bytes = format_mesh(m, "ply");
  EXPECT_EQ(bytes, format_ply(m, PlyEncoding::BinaryLittleEndian));
  expect_identical(parse_mesh(bytes, "PLY", "t.ply"), m);
}

TEST(PlyIo, ReadsEveryNumericTypeForCoordinatesCountsAndIndices) {
  // A unit right tetrahedron: coordinates 0 and 1 and indices up to 3 fit every type.
  const double positions[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const std::vector<std::string> types = {"char", "uchar", "short", "ushort",
                                          "int",  "uint",  "float", "double"};
  Mesh expected;
  for (const auto& p : positions) expected.V.push_back(Vec3(p[0], p[1], p[2]));
  for (const auto& f : faces) expected.F.push_back({f[0], f[1], f[2]});
  int files = 0;
  for (PlyEncoding e : kEncodings) {
    for (size_t t = 0; t < types.size(); ++t) {
      const std::string& coordinate = types[t];
      const std::string& count = types[t % 6];  // integer types only
      const std::string& index = types[(t + 3) % 6];
      // Old synonyms for the types, extra properties, extra elements, "vertex_index".
      const std::string header =
          "comment extra properties and elements are skipped\nelement none 0\n"
          "element material 2\n"
          "property uchar red\nproperty list uchar float weights\nelement vertex 4\n"
          "property float nx\nproperty " +
          coordinate + " x\nproperty " + coordinate + " y\nproperty " + coordinate +
          " z\nproperty list uint16 int8 tags\nelement face 4\nproperty uchar flags\n"
          "property list " +
          count + " " + index +
          " vertex_index\nproperty float quality\nelement edge 1\n"
          "property int vertex1\nproperty int vertex2\n";
      SCOPED_TRACE(std::string(encoding_name(e)) + " " + coordinate + " " + count + " " + index);
      PlyFile f(e, header);
      f.value("uchar", 7).value("uchar", 2).value("float", 0.5).value("float", 0.25).end();
      f.value("uchar", 9).value("uchar", 0).end();
      for (const auto& p : positions) {
        f.value("float", 0.75);
        for (double c : p) f.value(coordinate, c);
        f.value("ushort", 1).value("char", -5).end();
      }
      for (const auto& face : faces) {
        f.value("uchar", 1).value(count, 3);
        for (int v : face) f.value(index, v);
        f.value("float", 0.5).end();
      }
      f.value("int", 0).value("int", 1).end();
      expect_identical(parse_ply(f.str(), "types.ply"), expected);
      ++files;
    }
  }
  EXPECT_EQ(files, 24);
}

TEST(PlyIo, FloatCoordinatesReadAlikeInAsciiAndBinary) {
  // An ASCII float property is rounded to float, as a binary file holds it.
  const std::string header =
      "element vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\n"
      "property list uchar int vertex_indices\n";
  Mesh read[2];
  int k = 0;
  for (PlyEncoding e : {PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian}) {
    PlyFile f(e, header);
    f.value("float", 0.1).value("float", 0).value("float", 0).end();
    f.value("float", 1).value("float", 0.2).value("float", 0).end();
    f.value("float", 0).value("float", 1).value("float", 0.3).end();
    f.value("uchar", 3).value("int", 0).value("int", 1).value("int", 2).end();
    read[k++] = parse_ply(f.str(), "f.ply");
  }
  expect_identical(read[0], read[1]);
  EXPECT_EQ(read[0].V[0].x(), static_cast<double>(0.1f));
}

TEST(PlyIo, PolygonsAreCutAsOffCutsThem) {
  const std::string corners = "0 0 0\n2 0 0\n2 1 0\n1 2 0\n0 1 0\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\n"
      "property float y\nproperty float z\nelement face 2\n"
      "property list uchar uint vertex_indices\nend_header\n" +
      corners + "5 0 1 2 3 4\n4 0 1 2 2\n";
  const Mesh from_ply = parse_ply(ply, "p.ply");
  const Mesh from_off =
      parse_mesh("OFF\n5 2 0\n" + corners + "5 0 1 2 3 4\n4 0 1 2 2\n", "off", "p.off");
  expect_identical(from_ply, from_off);
  EXPECT_EQ(from_ply.F.size(), 5u);

  // Binary, where triangles before a polygon are read on a shorter path than the rest.
  const Mesh expected = parse_mesh("OFF\n5 4 0\n" + corners +
                                       "3 0 1 2\n5 0 1 2 3 4\n3 2 3 4\n"
                                       "3 4 0 1\n",
                                   "off", "p.off");
  for (PlyEncoding e : {PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian}) {
    SCOPED_TRACE(encoding_name(e));
    PlyFile f(e,
              "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
              "element face 4\nproperty list uchar int vertex_indices\n");
    for (const Vec3& p : expected.V)
      f.value("float", p.x()).value("float", p.y()).value("float", p.z());
    for (const auto& face :
         std::vector<std::vector<int>>{{0, 1, 2}, {0, 1, 2, 3, 4}, {2, 3, 4}, {4, 0, 1}}) {
      f.value("uchar", static_cast<double>(face.size()));
      for (int v : face) f.value("int", v);
    }
    expect_identical(parse_ply(f.str(), "p.ply"), expected);
  }
}

TEST(PlyIo, ReadsAndWritesThroughTheFileFunctions) {
  const std::string path =
      ::testing::TempDir() + "autocage_ply_io_" + std::to_string(::getpid()) + ".PLY";
  const Mesh m = awkward_tetrahedron();
  write_mesh(path, m);
  expect_identical(read_mesh(path), m);
  std::remove(path.c_str());
}

// An ASCII PLY of float vertices and two faces: `counts` declares the vertices, `data` follows.
std::string ascii_ply(const std::string& counts, const std::string& data) {
  return "ply\nformat ascii 1.0\n" + counts +
         "property float x\nproperty float y\nproperty float z\nelement face 2\n"
         "property list uchar int vertex_indices\nend_header\n" +
         data;
}

TEST(PlyIo, MalformedFilesAreOneLineErrorsNamingFileAndLine) {
  const std::string header_v4 = "element vertex 4\n";
  const std::string good_data = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n";
  ASSERT_EQ(parse_ply(ascii_ply(header_v4, good_data), "ok.ply").F.size(), 2u);

  const Mesh tetra = awkward_tetrahedron();
  const std::string binary = format_ply(tetra, PlyEncoding::BinaryLittleEndian);
  const size_t body = binary.find("end_header\n") + 11;
  std::string nan_binary = binary;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(&nan_binary[body + 8], &nan, sizeof nan);
  std::string big_index = binary;
  const int32_t seven = 7;
  std::memcpy(&big_index[body + 4 * 24 + 1 + 4], &seven, 4);
  std::string negative_index = binary;
  const int32_t minus = -1;
  std::memcpy(&negative_index[body + 4 * 24 + 13 + 1], &minus, 4);
  std::string lying = binary;
  lying.replace(lying.find("element face 4"), 14, "element face 5");
  std::string huge = binary;
  huge.replace(huge.find("element vertex 4"), 16, "element vertex 4000000000000");
  std::string two_corners = binary;
  two_corners[body + 4 * 24] = 2;
  std::string big_list = binary;
  big_list[body + 4 * 24] = static_cast<char>(200);

  struct Case {
    std::string data;
    const char* problem;
    long line;
  };
  const Case cases[] = {
      {"plx\n", "not a PLY file: starts with 'plx'", 1},
      {"\x7f"
       "ELF\x02",
       "not a PLY file", 1},
      {"ply\nformat ascii 1.0\nelement vertex 1\n", "without 'end_header'", 3},
      {"ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown PLY format", 2},
      {"ply\nformat ascii 2.0\nend_header\n", "unknown PLY version '2.0'", 2},
      {"ply\nelement vertex 1\nend_header\n", "no 'format' line", 3},
      {"ply\nformat ascii 1.0\nformat ascii 1.0\n", "a second 'format' line", 3},
      {"ply\nformat ascii 1.0\nproperty float x\n", "a property before any element", 3},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\n", "unknown property type 'real'",
       4},
      {"ply\nformat ascii 1.0\nelement vertex -1\n", "element count '-1' is not a count", 3},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int x\n",
       "list count type 'float' is not an integer type", 4},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\n",
       "two properties 'x'", 5},
      {"ply\nformat ascii 1.0\nelement vertex 1\nelement vertex 1\n", "a second element 'vertex'",
       4},
      {"ply\nformat ascii 1.0\nbanana\n", "unknown header line 'banana'", 3},
      {"ply\nformat binary_little_endian 1.0\nelement nothing 0\nelement nothing2 3\n"
       "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
       "element 'nothing2' has no properties", 4},
      {"ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
       "end_header\n3 0 1 2\n",
       "no 'vertex' element", 0},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "end_header\n",
       "'vertex' element has no 'z' property", 3},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n",
       "face indices are of type float", 7},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty uchar red\nend_header\n",
       "'face' element has no 'vertex_indices' list", 7},
      {ascii_ply("element vertex 99999999\n", good_data), "header declares 99999999 vertex", 3},
      {ascii_ply(header_v4, "0 0 0\n1 0 0\n0 1 0.0000000000\n"), "file ends after 3 of 4 vertex",
       12},
      {ascii_ply(header_v4, "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n"), "file ends after 1 of 2 face",
       14},
      {ascii_ply(header_v4, good_data + "3 0 1 2\n"), "data after the last element", 16},
      {ascii_ply(header_v4, "0 0 0\n1 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n"),
       "too few values for a vertex", 11},
      {ascii_ply(header_v4, "0 0 0 7\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n"),
       "more values than a vertex", 10},
      {ascii_ply(header_v4, "0 0 0\nnan 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n"),
       "coordinate x is not finite", 11},
      {ascii_ply(header_v4, "0 0 0\n1 0 inf\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n"),
       "coordinate z is not finite", 11},
      {ascii_ply(header_v4, "0 0 0\n1 0 1e39\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n"),
       "out of range for float", 11},
      {ascii_ply(header_v4, "0 0 0\n1 zero 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n"),
       "value 'zero' is not a number", 11},
      {ascii_ply(header_v4, "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 4\n3 0 1 3\n"),
       "vertex index 4 out of range [0, 4)", 14},
      {ascii_ply(header_v4, "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 -1 2\n3 0 1 3\n"),
       "vertex index -1 out of range", 14},
      {ascii_ply(header_v4, "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2.5\n3 0 1 3\n"),
       "value '2.5' is not an integer", 14},
      {ascii_ply(header_v4, "0 0 0\n1 0 0\n0 1 0\n0 0 1\n256 0 1 2\n3 0 1 3\n"),
       "value '256' is out of range for uchar", 14},
      {ascii_ply(header_v4, "0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 1\n3 0 1 3\n"),
       "face with 2 vertices (at least 3 needed)", 14},
      {ascii_ply(header_v4, "0 0 0\n1 0 0\n0 1 0\n0 0 1\n6 0 1 2 0 1 2\n3 0 1 3\n"),
       "face lists vertex 0 twice (corners 1 and 4)", 14},
      {ascii_ply(header_v4, "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\x01\n3 0 1 3\n"),
       "binary data (byte 0x01)", 14},
      {ascii_ply(header_v4, "0 0 0\n1 0 0\n2 0 0\n3 0 0\n3 0 1 2\n3 1 2 3\n"), "degenerate", 0},
      {binary.substr(0, binary.size() - 5), "file ends inside face 4 of 4", 0},
      {binary.substr(0, body + 99), "header declares 4 face elements, more than", 8},
      {binary + "x", "1 bytes after the last element", 0},
      {nan_binary, "vertex 1 of 4: a coordinate is not finite", 0},
      {big_index, "face 1 of 4: vertex index 7 out of range [0, 4)", 0},
      {negative_index, "face 2 of 4: vertex index -1 out of range", 0},
      {lying, "file ends inside face 5 of 5", 0},
      {huge, "header declares 4000000000000 vertex elements", 4},
      {two_corners, "face 1 of 4: face with 2 vertices", 0},
      {big_list, "file ends inside face 1 of 4", 0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string("expecting '") + c.problem + "'");
    try {
      parse_mesh(c.data, "ply", "broken.ply");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("broken.ply: ", 0), 0u) << what;
      EXPECT_NE(what.find(c.problem), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_EQ(e.line(), c.line) << what;
    }
  }
}

}  // namespace
}  // namespace autocage
