// The OBJ and OFF readers parse plain element lines on a fast path and hand every other line to
// the token-splitting code. These tests hold the two to one behaviour: unusual spellings of the
// same mesh read back bit for bit, errors keep their exact words and lines wherever they occur in
// a large file, and polygons (which tinyobjloader triangulates) keep their place among the
// triangles and its way of cutting them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/mesh_io.h"

namespace autocage {
namespace {

namespace fs = std::filesystem;

void expect_identical(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.V.size(), b.V.size());
  for (size_t i = 0; i < a.V.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      // Bits, not values: -0.0 against 0.0 would be a difference.
      EXPECT_EQ(std::memcmp(&a.V[i][k], &b.V[i][k], sizeof(double)), 0)
          << "vertex " << i << " axis " << k << ": " << a.V[i][k] << " vs " << b.V[i][k];
    }
  }
  EXPECT_EQ(a.F, b.F);
}

// The message parse_mesh raises for `data`, or "" if it reads.
std::string error_of(const std::string& data, const char* format) {
  try {
    parse_mesh(data, format, "m");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A grid of n x n quads cut into triangles, with coordinates that need all 17 digits.
Mesh grid_mesh(int n) {
  Mesh m;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j)
      m.V.push_back(Vec3(i / 3.0, j / 7.0, std::sin(0.1 * i + 0.2 * j) * 1e-3));
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j, b = a + n + 1;
      m.F.push_back({a, b, b + 1});
      m.F.push_back({a, b + 1, a + 1});
    }
  }
  return m;
}

TEST(MeshIoFastPath, UnusualSpellingsReadAsThePlainFile) {
  const Mesh plain_obj =
      parse_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 0.25\nf 1 2 3\nf 1 2 4\n", "obj", "p.obj");
  // Leading '+', leading zeros, an underflow to zero, tabs, extra coordinates, comments, blank
  // lines, CR and CRLF line ends, relative and attribute indices, and a last line with no line
  // end.
  const Mesh odd_obj = parse_mesh(
      "# odd\r\nv +0 0 1e-400 1\r\n\r\nv\t1.0\t+0\t0e5\rv 0 01 0 0.5 0.5 0.5\n  v 0 0 +2.5e-1\n"
      "g x\nf 1/1 2/1/1 3//1\nf\t-4 -3 -1",
      "obj", "o.obj");
  expect_identical(plain_obj, odd_obj);

  const Mesh plain_off =
      parse_mesh("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 0.25\n3 0 1 2\n3 0 1 3\n", "off", "p.off");
  const Mesh odd_off = parse_mesh(
      "OFF # header\r\n4 2 0\r\n# vertices\r\n+0 0 1e-400\r\n1.0\v+0\f0e5 255 0 0\r"
      "\n0 01 0\n  \t\n0 0 +2.5e-1#\n3 0 1 +2 9 9 9\n03\t0 1 3 # last",
      "off", "o.off");
  expect_identical(plain_off, odd_off);
}

TEST(MeshIoFastPath, WrittenMeshesReadBackExactly) {
  const Mesh m = grid_mesh(40);
  for (const char* format : {"obj", "off"}) {
    SCOPED_TRACE(format);
    expect_identical(parse_mesh(format_mesh(m, format), format, "g"), m);
  }
}

TEST(MeshIoFastPath, CoordinatesAreWhatFromCharsGives) {
  // Decimals of 1 to 18 digits with the point anywhere (the reader divides those of up to 15 by a
  // power of ten itself), some with an exponent, against from_chars on the same text.
  std::mt19937 rng(7);
  std::vector<std::string> numbers;
  for (int i = 0; i < 30000; ++i) {
    std::string d = rng() % 2 ? "-" : "";
    const int digits = 1 + static_cast<int>(rng() % 18), point = static_cast<int>(rng() % 20);
    for (int k = 0; k < digits; ++k) {
      if (k == point) d += '.';
      d += static_cast<char>('0' + rng() % 10);
    }
    if (point == digits) d += '.';
    if (rng() % 10 == 0) d += "e" + std::to_string(static_cast<int>(rng() % 60) - 30);
    numbers.push_back(d);
  }
  std::string obj, off = "OFF\n" + std::to_string(numbers.size() / 3) + " 0 0\n";
  for (size_t i = 0; i + 2 < numbers.size(); i += 3) {
    obj += "v " + numbers[i] + " " + numbers[i + 1] + " " + numbers[i + 2] + "\n";
    off += numbers[i] + " " + numbers[i + 1] + " " + numbers[i + 2] + "\n";
  }
  obj += "f 1 2 3\n";
  // An OFF with no faces is refused, so the OBJ is read for the values and the OFF for its
  // message, which proves it read every vertex line.
  const Mesh m = parse_mesh(obj, "obj", "n.obj");
  ASSERT_EQ(m.V.size(), numbers.size() / 3);
  for (size_t i = 0; i < m.V.size() * 3; ++i) {
    double expected = 0;
    std::from_chars(numbers[i].data(), numbers[i].data() + numbers[i].size(), expected);
    const double got = m.V[i / 3][static_cast<int>(i % 3)];
    EXPECT_EQ(std::memcmp(&got, &expected, sizeof got), 0) << numbers[i] << " read as " << got;
  }
  EXPECT_EQ(error_of(off, "off"), "m: no faces (" + std::to_string(m.V.size()) + " vertices only)");
}

TEST(MeshIoFastPath, ErrorsKeepTheirWordsAndLines) {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::string off = "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n";
  const struct {
    const char* format;
    std::string data;
    const char* message;
  } cases[] = {
      {"obj", tri + "v +1 +-1 0\n", "m: coordinate '+-1' is not a number (line 5)"},
      {"obj", tri + "v 1e-400 0x10 0\n", "m: coordinate '0x10' is not a number (line 5)"},
      {"obj", tri + "v 1 2 3#\n", "m: coordinate '3#' is not a number (line 5)"},
      {"obj", tri + "v 1 2 nan(0)\n", "m: coordinate 'nan(0)' is not finite (line 5)"},
      {"obj", tri + "v 1 2 -1e999\n", "m: coordinate '-1e999' is out of range (line 5)"},
      {"obj", tri + "v 1 2\r\n", "m: vertex needs 3 coordinates, found 2 (line 5)"},
      {"obj", "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 -4\r",
       "m: vertex index '-4' out of range (3 defined so far) (line 4)"},
      {"obj", tri + "f 1 2 3 4\n", "m: vertex index '4' out of range (3 defined so far) (line 5)"},
      {"obj", tri + "f 1 2 1000000000\n",
       "m: vertex index '1000000000' out of range (3 defined so far) (line 5)"},
      {"obj", tri + "f 1 2 3\f\n", "m: vertex index '3\\x0c' is not an integer (line 5)"},
      {"obj", tri + "f 1 2 3 #4\n", "m: vertex index '#4' is not an integer (line 5)"},
      {"obj", tri + "f 1/1 2/-0 3/1\n", "m: texture index 0 (OBJ counts from 1) (line 5)"},
      {"obj", tri + "f 1// 2 3\n", "m: normal index '' is not an integer (line 5)"},
      {"obj", tri + "f 1//99999999999 2 3\n",
       "m: normal index '99999999999' is too large (line 5)"},
      {"obj", tri + "f 1 2 3/4/5/6\n", "m: face corner '3/4/5/6' has more than 3 indices (line 5)"},
      {"obj", tri + "f 1 2\n", "m: face with 2 vertices (at least 3 needed) (line 5)"},
      {"off", off + "1 1 #1\n3 0 1 2\n3 0 1 3\n",
       "m: vertex needs 3 coordinates, found 2 (line 6)"},
      {"off", off + "1 1 1,5\n3 0 1 2\n3 0 1 3\n", "m: coordinate '1,5' is not a number (line 6)"},
      {"off", off + "1 1 inf\n3 0 1 2\n3 0 1 3\n", "m: coordinate 'inf' is not finite (line 6)"},
      {"off", off + "1 1 1\n3 0 1 2\n3 0 1 -3\n",
       "m: vertex index '-3' out of range [0, 4) (line 8)"},
      {"off", off + "1 1 1\n3 0 1 2\n3 0 1#3\n",
       "m: face lists 3 vertices but has 2 indices (line 8)"},
      {"off", off + "1 1 1\n3 0 1 2\n9999999999 0 1 3\n",
       "m: face lists 2147483648 vertices but has 3 indices (line 8)"},
      {"off", off + "1 1 1\n3 0 1 2\n3 0 1 99999999999999999999\n",
       "m: vertex index '99999999999999999999' out of range [0, 4) (line 8)"},
      {"off", "OFF\r4 2 0\r0 0 0\r1 0 0\r0 1 0\r1 1 1\r\r\r3 0 1 2\r3 0 1 3.\r",
       "m: vertex index '3.' is not an integer (line 10)"},
      {"off", off + "1 1 1\n3 0 1 2\n\n# end\n", "m: file ends after 1 of 2 faces (line 9)"},
      {"off", off, "m: file ends after 3 of 4 vertices (line 5)"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.data);
    EXPECT_EQ(error_of(c.data, c.format), c.message);
  }
}

TEST(MeshIoFastPath, AnErrorDeepInALargeFileNamesItsLine) {
  const Mesh m = grid_mesh(60);  // 3721 vertices, 7200 faces
  const std::string obj = format_mesh(m, "obj"), off = format_mesh(m, "off");
  // The first line of each file is a comment or the header, so vertex i is on line i + 2.
  std::string bad_obj = obj;
  bad_obj.insert(bad_obj.find("\nf "), "\nv 1 2 three");
  EXPECT_EQ(error_of(bad_obj, "obj"), "m: coordinate 'three' is not a number (line 3723)");
  std::string bad_off = off;
  bad_off += "3 0 1 3721\n";
  bad_off.replace(bad_off.find("OFF\n3721 7200"), 13, "OFF\n3721 7201");
  EXPECT_EQ(error_of(bad_off, "off"), "m: vertex index '3721' out of range [0, 3721) (line 10924)");
  // The last face cut short, with no line end after it.
  EXPECT_EQ(error_of(off.substr(0, off.rfind(' ')), "off"),
            "m: face lists 3 vertices but has 2 indices (line 10923)");
}

TEST(MeshIoFastPath, PolygonsKeepTheirPlaceAmongTriangles) {
  const std::string obj =
      "v 0 0 0\nv 2 0 0\nv 1 1 0\nv 0 1 0\nv 3 0 0\nv 3 3 0\nv 2.5 2 0\nv 0 0 1\n"
      "v 10 0 0\nv 11 0 0\nv 11 1 0\nv 10.5 1.5 0\nv 10 1 0\n"
      "f 1 2 8\n"
      "f 1 2 3 4\n"  // cut along its shorter diagonal, 1-3
      "f 1 4 8\n"
      "f 2 5 6 7\n"  // here 2-4 is the shorter
      "f -12 -10 -13\n"
      "f 9 10 11 12 13\n"  // a pentagon of area 1.25
      "f 8 1 2\n";
  const Mesh m = parse_mesh(obj, "obj", "p.obj");
  ASSERT_EQ(m.F.size(), 11u);
  const std::vector<Tri> before = {{0, 1, 7}, {0, 1, 2}, {0, 2, 3}, {0, 3, 7},
                                   {1, 4, 6}, {4, 5, 6}, {1, 3, 0}};
  EXPECT_EQ(std::vector<Tri>(m.F.begin(), m.F.begin() + 7), before);
  double area = 0;
  for (int f = 7; f < 10; ++f) {
    for (int v : m.F[f]) EXPECT_TRUE(v >= 8 && v <= 12) << v;
    area += face_area(m, f);
  }
  EXPECT_NEAR(area, 1.25, 1e-12);
  EXPECT_EQ(m.F[10], (Tri{7, 0, 1}));
}

TEST(MeshIoFastPath, PolygonCornersSharedOrRepeatedReadTheSame) {
  // The same two quads, once with shared corners and relative indices, once with the corners
  // named by absolute indices: tinyobjloader cuts both alike.
  const Mesh shared = parse_mesh(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1.5 0\n"
      "f 1 2 3 4\nf -5 -2 -1 -4\nf 1 1 2 3\n",
      "obj", "s.obj");
  const Mesh copied = parse_mesh(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1.5 0\n"
      "f 1 2 3 4\nf 2 5 6 3\nf 1 1 2 3\n",
      "obj", "c.obj");
  EXPECT_EQ(shared.F, copied.F);
  ASSERT_EQ(shared.F.size(), 6u);
  for (size_t f = 0; f < 4; ++f) EXPECT_GT(face_area(shared, static_cast<int>(f)), 0.0) << f;
}

// A binary STL of the mesh's triangles, corners as floats.
std::string binary_stl_of(const Mesh& m) {
  std::string s(80, ' ');
  const uint32_t n = static_cast<uint32_t>(m.F.size());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const Tri& t : m.F) {
    float record[12] = {0, 0, 1};
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) record[3 + 3 * c + k] = static_cast<float>(m.V[t[c]][k]);
    }
    s.append(reinterpret_cast<const char*>(record), sizeof record);
    s.append(2, '\0');
  }
  return s;
}

TEST(MeshIoFastPath, StlMergesEqualPositionsInOrderOfFirstAppearance) {
  // Enough corners to make the merging table grow several times.
  Mesh m = grid_mesh(120);
  // Positions that floats hold, so that the file keeps them all apart.
  for (int i = 0; i <= 120; ++i) {
    for (int j = 0; j <= 120; ++j)
      m.V[static_cast<size_t>(i * 121 + j)] = Vec3(0.25 * i, 0.125 * j, 0.5 * ((i * j) % 7));
  }
  const Mesh read = parse_mesh(binary_stl_of(m), "stl", "g.stl");
  // The reference: number positions as the triangles first reach them.
  std::map<std::array<double, 3>, int> seen;
  std::vector<Vec3> order;
  std::vector<Tri> faces;
  for (const Tri& t : m.F) {
    Tri f;
    for (int c = 0; c < 3; ++c) {
      const Vec3& p = m.V[t[c]];
      auto [it, inserted] =
          seen.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(order.size()));
      if (inserted) order.push_back(p);
      f[c] = it->second;
    }
    faces.push_back(f);
  }
  ASSERT_EQ(read.V.size(), m.V.size());
  ASSERT_EQ(order.size(), m.V.size());
  for (size_t i = 0; i < order.size(); ++i) ASSERT_EQ(read.V[i], order[i]) << i;
  EXPECT_EQ(read.F, faces);

  // -0.0 and 0.0 are one position, which keeps the bits it first came with.
  const std::string stl =
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex -0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 -0 0\nvertex 0 1 0\n"
      "vertex 1 0 -0.0\nendloop\nendfacet\nendsolid s\n";
  const Mesh z = parse_mesh(stl, "stl", "z.stl");
  ASSERT_EQ(z.V.size(), 3u);
  EXPECT_EQ(z.F, (std::vector<Tri>{{0, 1, 2}, {0, 2, 1}}));
  EXPECT_TRUE(std::signbit(z.V[0].x()));
  EXPECT_FALSE(std::signbit(z.V[1].z()));
}

// A file larger than the reader's 1 MB threshold for backing memory at once.
class MeshIoLargeFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("autocage_fast_path_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(MeshIoLargeFile, ReadMeshGivesWhatParseMeshGives) {
  const Mesh m = grid_mesh(150);  // 22801 vertices, 45000 faces: about 1.4 MB of text
  for (const char* format : {"obj", "off"}) {
    SCOPED_TRACE(format);
    const std::string text = format_mesh(m, format);
    ASSERT_GT(text.size(), 1u << 20);
    const fs::path file = dir_ / (std::string("grid.") + format);
    std::ofstream(file, std::ios::binary) << text;
    const Mesh read = read_mesh(file.string());
    expect_identical(read, m);
    expect_identical(read, parse_mesh(text, format, "g"));
  }
}

}  // namespace
}  // namespace autocage
