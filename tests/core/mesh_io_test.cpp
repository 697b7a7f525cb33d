#include "core/mesh_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/errors.h"

namespace autocage {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

// A fresh folder per test, removed afterwards.
class MeshIoFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("autocage_mesh_io_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  size_t entries() const {
    return static_cast<size_t>(std::distance(fs::directory_iterator(dir_), {}));
  }
  fs::path dir_;
};

// Coordinates that a %g-style writer would not bring back exactly.
Mesh awkward_tetrahedron() {
  Mesh m;
  m.V = {Vec3(0.1, 0.2, 0.30000000000000004), Vec3(1.0 / 3.0, -2.0 / 7.0, 1e-300),
         Vec3(5e-324, 1.7976931348623157e308, -0.0), Vec3(123456789.123456789, -1e-17, 2.5)};
  m.F = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

void expect_same_mesh(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.V.size(), b.V.size());
  for (size_t i = 0; i < a.V.size(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.V[i][k], b.V[i][k]) << "vertex " << i << " axis " << k;
  }
  EXPECT_EQ(a.F, b.F);
}

// Every face index in range and every coordinate finite: what any successful read must give.
void expect_valid(const Mesh& m) {
  for (const Vec3& p : m.V) EXPECT_TRUE(p.allFinite());
  for (const Tri& t : m.F) {
    for (int v : t) {
      EXPECT_GE(v, 0);
      EXPECT_LT(v, static_cast<int>(m.V.size()));
    }
  }
}

TEST_F(MeshIoFiles, ObjRoundTripKeepsCoordinatesExactly) {
  const Mesh m = awkward_tetrahedron();
  write_mesh(path("t.obj"), m);
  expect_same_mesh(read_mesh(path("t.obj")), m);
  EXPECT_EQ(entries(), 1u);  // no temporary left behind
}

TEST_F(MeshIoFiles, OffRoundTripKeepsCoordinatesExactly) {
  const Mesh m = awkward_tetrahedron();
  write_mesh(path("t.off"), m);
  expect_same_mesh(read_mesh(path("t.off")), m);
}

TEST_F(MeshIoFiles, ExtensionsAreCaseInsensitive) {
  const Mesh m = awkward_tetrahedron();
  write_mesh(path("T.OBJ"), m);
  write_mesh(path("T.Off"), m);
  expect_same_mesh(read_mesh(path("T.OBJ")), m);
  expect_same_mesh(read_mesh(path("T.Off")), m);
}

TEST(MeshIo, FormatMeshRoundTripsInMemoryAndRefusesBadMeshes) {
  const Mesh m = awkward_tetrahedron();
  expect_same_mesh(parse_mesh(format_mesh(m, "obj"), "obj", "m.obj"), m);
  expect_same_mesh(parse_mesh(format_mesh(m, "OFF"), "off", "m.off"), m);
  EXPECT_THROW(format_mesh(m, "stl"), OptionError);
  Mesh inf = m;
  inf.V[3].z() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(format_mesh(inf, "obj"), Error);
  Mesh negative = m;
  negative.F[2][0] = -1;
  EXPECT_THROW(format_mesh(negative, "off"), Error);
}

TEST(MeshIo, AssetsLoadWithKnownCounts) {
  struct Asset {
    const char* file;
    size_t faces;
    size_t vertices;
  };
  const Asset assets[] = {{"bunny.obj", 3674, 0},       {"cow.off", 5804, 2904},
                          {"elephant.off", 5558, 2775}, {"knot.off", 4160, 2080},
                          {"hand.off", 2390, 1197},     {"fandisk.off", 12946, 6475},
                          {"mushroom.off", 4608, 2337}};
  for (const Asset& a : assets) {
    SCOPED_TRACE(a.file);
    const Mesh m = read_mesh(std::string(AUTOCAGE_ASSETS) + "/" + a.file);
    EXPECT_EQ(m.F.size(), a.faces);
    if (a.vertices > 0) {
      EXPECT_EQ(m.V.size(), a.vertices);
    }
    expect_valid(m);
    EXPECT_GT(surface_area(m), 0.0);
  }
}

TEST(MeshIo, BunnyKeepsFileVertexOrder) {
  const Mesh m = read_mesh(std::string(AUTOCAGE_ASSETS) + "/bunny.obj");
  // The first 'v' line of bunny.obj.
  EXPECT_EQ(m.V[0], Vec3(1.301895, 0.122622, 2.550061));
}

TEST(MeshIo, ObjNegativeIndicesAreRelative) {
  const Mesh abs = parse_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "obj", "a.obj");
  const Mesh rel = parse_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n", "obj", "r.obj");
  EXPECT_EQ(rel.F, abs.F);
  // Relative to the vertices read so far, not to the whole file.
  const Mesh later =
      parse_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1\nf -4 -3 -1\n", "obj", "l.obj");
  ASSERT_EQ(later.F.size(), 2u);
  EXPECT_EQ(later.F[1], (Tri{0, 1, 3}));
}

TEST(MeshIo, ObjTriangulatesMixedPolygons) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nv 0 0 2\n"
      "f 1 2 6\n"       // triangle
      "f 1 2 3 4\n"     // quad: 2 triangles
      "f 1 2 3 5 4\n";  // pentagon: 3 triangles
  const Mesh m = parse_mesh(obj, "obj", "mixed.obj");
  EXPECT_EQ(m.F.size(), 6u);
  EXPECT_NEAR(face_area(m, 0), 1.0, 1e-12);
  expect_valid(m);
  // The quad and pentagon triangulations must cover their areas exactly.
  double quad = face_area(m, 1) + face_area(m, 2);
  double pentagon = face_area(m, 3) + face_area(m, 4) + face_area(m, 5);
  EXPECT_NEAR(quad, 1.0, 1e-12);
  EXPECT_NEAR(pentagon, 1.25, 1e-12);
}

TEST(MeshIo, ObjKeepsDuplicateAndUnusedVerticesInOrder) {
  const std::string obj =
      "# comment\nv 9 9 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\ng part\nusemtl x\ns 1\n"
      "f 2 3 4\nf 2 5 4\nv 7 7 7\n";
  const Mesh m = parse_mesh(obj, "obj", "dup.obj");
  ASSERT_EQ(m.V.size(), 6u);
  EXPECT_EQ(m.V[0], Vec3(9, 9, 9));
  EXPECT_EQ(m.V[4], Vec3(1, 0, 0));
  EXPECT_EQ(m.V[5], Vec3(7, 7, 7));
  EXPECT_EQ(m.F, (std::vector<Tri>{{1, 2, 3}, {1, 4, 3}}));
}

TEST(MeshIo, DegenerateFacesBesideGoodOnesAreKept) {
  // Only a mesh with no area at all is refused; single bad faces are the caller's business.
  const Mesh m = parse_mesh("OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n2 0 0\n3 0 1 2\n3 0 1 3\n3 2 2 1\n",
                            "off", "d.off");
  EXPECT_EQ(m.F.size(), 3u);
  EXPECT_EQ(face_area(m, 1), 0.0);
}

TEST(MeshIo, PolygonsListingAVertexTwiceAreRefused) {
  // The same quad listed twice, and two triangles pinched at a vertex: neither is a simple
  // polygon, and any triangulation of them would be a guess.
  const std::string v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 2 0\nv 2 1 0\n";
  const std::string off_v = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 2 0\n2 1 0\n";
  const struct {
    const char* format;
    std::string data;
    const char* problem;
    long line;
  } cases[] = {
      {"obj", v + "f 1 2 3\nf 1 2 3 4 1 2 3 4\n", "face lists vertex 1 twice (corners 1 and 5)", 8},
      {"obj", v + "f 1 2 3 5 -4 6\n", "face lists vertex 3 twice (corners 3 and 5)", 7},
      {"obj", v + "f 1/1 2/1 1/1 2/1\n", "face lists vertex 1 twice (corners 1 and 3)", 7},
      {"off", "OFF\n6 2 0\n" + off_v + "3 0 1 2\n8 0 1 2 3 0 1 2 3\n",
       "face lists vertex 0 twice (corners 1 and 5)", 10},
      {"off", "OFF\n6 1 0\n" + off_v + "7 0 1 2 2 4 5 2\n", "vertex 2 twice (corners 3 and 7)", 9},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.data);
    try {
      parse_mesh(c.data, c.format, "twice");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.problem), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not a simple polygon"), std::string::npos) << e.what();
      EXPECT_EQ(e.line(), c.line) << e.what();
    }
  }
  // A polygon too long to compare its corners pair by pair.
  std::string ring = "OFF\n40 1 0\n";
  for (int i = 0; i < 40; ++i)
    ring +=
        std::to_string(std::cos(i * 0.157)) + " " + std::to_string(std::sin(i * 0.157)) + " 0\n";
  std::string face = "41";
  for (int i = 0; i < 40; ++i) face += " " + std::to_string(i);
  EXPECT_EQ(parse_mesh(ring + face + " 39\n", "off", "ring").F.size(),
            39u);  // a repeat of the last
  EXPECT_THROW(parse_mesh(ring + face + " 17\n", "off", "ring"), InputError);
}

TEST(MeshIo, PolygonsRepeatingTheCornerBeforeLoadAsToday) {
  // A repeat of the corner just before (cyclically) is a zero-length edge, as writers that pad
  // triangles into quads leave: kept, its triangles as they always were.
  const std::string v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
  const Mesh padded = parse_mesh(v + "f 1 2 3 3\nf 1 3 4 1\n", "obj", "padded.obj");
  EXPECT_EQ(padded.F, (std::vector<Tri>{{0, 1, 2}, {1, 2, 2}, {0, 2, 3}, {0, 3, 0}}));
  const Mesh off = parse_mesh("OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 2\n5 0 0 2 3 0\n",
                              "off", "padded.off");
  EXPECT_EQ(off.F, (std::vector<Tri>{{0, 1, 2}, {0, 2, 2}, {0, 0, 2}, {0, 2, 3}, {0, 3, 0}}));
}

TEST(MeshIo, ObjAcceptsTextureAndNormalIndicesAndCrlf) {
  const std::string obj =
      "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nvt 0 0\r\nvn 0 0 1\r\n"
      "f 1/1/1 2/1/1 3/1/1\r\nf 1//1 2//1 3//1\r\nf 1/1 2/1 3/1\r\nf\t-3/-1/-1 -2/-1/-1 -1/-1/-1";
  const Mesh m = parse_mesh(obj, "obj", "attr.obj");
  EXPECT_EQ(m.F, (std::vector<Tri>(4, Tri{0, 1, 2})));
}

TEST(MeshIo, ObjIgnoresElementsWithoutGeometry) {
  // With a quad in it, tinyobjloader reads the file too: these lines must not upset it.
  const std::string obj =
      "mtllib none.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nl 1 2/1 -1\np 1 -2\n"
      "vw 1 0 0.5 2 0.5\ng part\nusemtl x\ns 1\nt crease 2/1 1 2 1.0\nt corner 0/0/1 x\no thing\n"
      "f 1 2 3 4\ns off\nf 1 3 2\n";
  const Mesh m = parse_mesh(obj, "obj", "extra.obj");
  EXPECT_EQ(m.F, (std::vector<Tri>{{0, 1, 3}, {1, 2, 3}, {0, 2, 1}}));
}

TEST(MeshIo, ObjRefusesLinesTinyobjloaderWouldMisread) {
  // It fails on these, or sizes a tag's tables by what the line claims.
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::pair<const char*, const char*> cases[] = {
      {"l 0 1\n", "vertex index 0"},
      {"p 1 0\n", "vertex index 0"},
      {"l 1/0 2\n", "texture index 0"},
      {"l 1//0 2\n", "normal index 0"},
      {"l 1/1/1/1 2\n", "more than 3 indices"},
      {"p x\n", "not an integer"},
      {"p  \n", "'p' line lists no vertices"},
      {"vw 1 -1 0.5\n", "joint '-1' is not a count"},
      {"vw 1 \n", "not 'vw VERTEX JOINT WEIGHT ...'"},
      {"vw 1 0 0.5 2\n", "not 'vw VERTEX JOINT WEIGHT ...'"},
      {"vw 1 0 heavy\n", "skin weight 'heavy' is not a number"},
      {"t crease 9999/9999/9999\n", "declares 29997 values but has 0"},
      {"t crease 1/x 2\n", "tag size 'x' is not a count"},
      {"t crease 1/1/1/1 2 3 4 5\n", "not INTS/REALS/STRINGS"},
  };
  for (const auto& [line, problem] : cases) {
    SCOPED_TRACE(line);
    try {
      parse_mesh(tri + line, "obj", "m.obj");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
      EXPECT_EQ(e.line(), 5);
    }
  }
  // tinyobjloader copies every tag into every group after it: a file with polygons that would
  // have it make millions of copies is refused before it is read.
  std::string quads = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
  for (int i = 0; i < 2000; ++i) quads += "t crease 2/1 1 2 1.0\n";
  std::string triangles = quads;
  for (int i = 0; i < 3000; ++i) {
    quads += "g g" + std::to_string(i) + "\nf 1 2 3 4\n";
    triangles += "g g" + std::to_string(i) + "\nf 1 2 3\n";
  }
  EXPECT_THROW(parse_mesh(quads, "obj", "m.obj"), InputError);
  // Without polygons tinyobjloader does not read the file, and nothing is copied.
  EXPECT_EQ(parse_mesh(triangles, "obj", "m.obj").F.size(), 3000u);
}

TEST(MeshIo, ObjCoordinatesAreCorrectlyRounded) {
  const Mesh m = parse_mesh("v 0.1 +0.2 0.30000000000000004\nv 1e-400 1 0\nv 0 0 1\nf 1 2 3\n",
                            "obj", "exact.obj");
  EXPECT_EQ(m.V[0], Vec3(0.1, 0.2, 0.30000000000000004));
  EXPECT_EQ(m.V[1].x(), 0.0);  // underflow is a legal zero
}

TEST(MeshIo, OffVariantsLoad) {
  // Header and counts on one line, comments, blank lines, colours after coordinates and faces.
  const std::string coff =
      "COFF 4 2 0  # counts here\n\n# a comment\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
      "1 1 0 0 0 255 255\n0 1 0 1 1 1 1\n3 0 1 2 255 0 0\n3 0 2 3\n";
  Mesh m = parse_mesh(coff, "off", "c.off");
  EXPECT_EQ(m.V.size(), 4u);
  EXPECT_EQ(m.F, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}}));

  const std::string noff = "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n";
  m = parse_mesh(noff, "off", "n.off");
  EXPECT_EQ(m.V[1], Vec3(1, 0, 0));
  EXPECT_EQ(m.F.size(), 1u);

  // A quad and a pentagon are fanned; CR line endings work too.
  const std::string polys =
      "OFF\r5 2 0\r0 0 0\r1 0 0\r1 1 0\r0 1 0\r0.5 1.5 0\r4 0 1 2 3\r5 0 1 2 4 3\r";
  m = parse_mesh(polys, "off", "p.off");
  EXPECT_EQ(m.F, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 4}, {0, 4, 3}}));
}

// A binary STL: 80-byte header, count, then per triangle a normal, 3 corners and 2 spare bytes.
std::string binary_stl(const std::vector<std::array<float, 9>>& triangles,
                       const std::string& header = "binary") {
  std::string s(80, ' ');
  s.replace(0, header.size(), header);
  uint32_t n = static_cast<uint32_t>(triangles.size());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : triangles) {
    float normal[3] = {0, 0, 1};
    s.append(reinterpret_cast<const char*>(normal), 12);
    s.append(reinterpret_cast<const char*>(t.data()), 36);
    s.append(2, '\0');
  }
  return s;
}

const std::vector<std::array<float, 9>> kTwoTriangles = {{0, 0, 0, 1, 0, 0, 1, 1, 0},
                                                         {0, 0, 0, 1, 1, 0, 0, 1, 0}};

TEST(MeshIo, BinaryStlIsIndexed) {
  const Mesh m = parse_mesh(binary_stl(kTwoTriangles), "stl", "b.stl");
  EXPECT_EQ(m.V.size(), 4u);  // two corners shared
  EXPECT_EQ(m.F, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(m.V[2], Vec3(1, 1, 0));
}

TEST(MeshIo, BinaryStlWhoseHeaderSaysSolidIsBinary) {
  const Mesh m = parse_mesh(binary_stl(kTwoTriangles, "solid exported"), "stl", "s.stl");
  EXPECT_EQ(m.F.size(), 2u);
  EXPECT_EQ(m.V.size(), 4u);
}

TEST(MeshIo, AsciiStlIsIndexed) {
  const std::string stl =
      "solid square\n"
      "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n"
      "      vertex 1 1 0\n    endloop\n  endfacet\n"
      "  FACET NORMAL 0 0 1\n    OUTER LOOP\n      VERTEX 0 0 0\n      VERTEX 1 1 0\n"
      "      VERTEX 0 1 0\n    ENDLOOP\n  ENDFACET\n"
      "endsolid square\n";
  const Mesh m = parse_mesh(stl, "stl", "a.stl");
  EXPECT_EQ(m.V.size(), 4u);
  EXPECT_EQ(m.F, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}}));
}

TEST_F(MeshIoFiles, ReadsStlFromDisk) {
  write_bytes(path("b.STL"), binary_stl(kTwoTriangles));
  EXPECT_EQ(read_mesh(path("b.STL")).F.size(), 2u);
}

struct BadInput {
  const char* format;
  std::string data;
  const char* problem;  // a piece of the expected message
  long line;            // 0 when no line applies
};

std::string with_nul() { return std::string("v 0 0 0\nv 1 0\0 0\n", 17); }

TEST(MeshIo, MalformedInputRaisesInputErrorNamingFileAndLine) {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::string off_head = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  std::string stl_nan = binary_stl(kTwoTriangles);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&stl_nan[84 + 50 + 12 + 4], &nan, 4);
  std::string stl_huge = binary_stl(kTwoTriangles);
  const uint32_t huge = 0xffffffffu;
  std::memcpy(&stl_huge[80], &huge, 4);
  const std::string ascii_facet =
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\n";

  const BadInput cases[] = {
      {"obj", "", "empty", 0},
      {"obj", with_nul(), "binary data", 2},
      {"obj", "\x89PNG\r\n\x1a\n garbage", "binary data (byte 0x1a)", 2},
      {"obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "not finite", 2},
      {"obj", "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n", "not finite", 3},
      {"obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n", "out of range", 2},
      {"obj", "v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n", "not a number", 2},
      {"obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "3 coordinates", 1},
      {"obj", tri + "f 1 2 4\n", "out of range", 4},
      {"obj", tri + "f 1 2 99999999999999999999\n", "out of range", 4},
      {"obj", tri + "f 0 1 2\n", "index 0", 4},
      {"obj", tri + "f -4 -2 -1\n", "out of range", 4},
      {"obj", tri + "f 1 2\n", "at least 3", 4},
      {"obj", tri + "f 1 2 x\n", "not an integer", 4},
      {"obj", tri + "f 1/0 2/1 3/1\n", "texture index 0", 4},
      {"obj", tri + "f 1/1/1/1 2 3\n", "more than 3", 4},
      {"obj", tri, "no faces", 0},
      {"obj", "just some words\nand more\n", "no vertices and no faces", 0},
      {"obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n", "degenerate", 0},
      {"off", "", "empty", 0},
      {"off",
       "\x7f"
       "ELF\x01\x02",
       "binary data", 1},
      {"off", "ply\nformat ascii 1.0\n", "not an OFF file: starts with 'ply'", 1},
      {"off", "# only a comment\n", "no OFF header", 0},
      {"off", "OFF\n", "counts", 1},
      {"off", "OFF\n-3 1 0\n", "negative", 2},
      {"off", "OFF\n3 -1 0\n", "negative", 2},
      {"off", "OFF\n99999999999 1 0\n", "too large", 2},
      {"off", "OFF\n2000000000 2000000000 0\n0 0 0\n", "file ends after 1 of 2000000000", 3},
      {"off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "file ends after 2 of 3 vertices", 4},
      {"off", off_head, "file ends after 0 of 1 faces", 5},
      {"off", "OFF\n3 1 0\n0 0 0\n1 NaN 0\n0 1 0\n3 0 1 2\n", "not finite", 4},
      {"off", off_head + "3 0 1 3\n", "out of range", 6},
      {"off", off_head + "3 0 -1 2\n", "out of range", 6},
      {"off", off_head + "2 0 1\n", "at least 3", 6},
      {"off", off_head + "-5 0 1\n", "at least 3", 6},
      {"off", off_head + "4 0 1 2\n", "has 3 indices", 6},
      {"off", off_head + "3 0 1 2.5\n", "not an integer", 6},
      {"off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "no faces", 0},
      {"off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n", "degenerate", 0},
      {"off", "OFF BINARY\n", "binary OFF", 1},
      {"off", "4OFF\n3 1 0\n", "not an OFF file", 1},
      {"stl", "", "empty", 0},
      {"stl", "garbage", "not an STL file", 0},
      {"stl", binary_stl(kTwoTriangles).substr(0, 84 + 50 + 20), "declares 2 triangles", 0},
      {"stl", stl_huge, "declares 4294967295 triangles", 0},
      {"stl", stl_nan, "non-finite", 0},
      {"stl", binary_stl({{0, 0, 0, 1, 1, 1, 2, 2, 2}}), "degenerate", 0},
      {"stl", ascii_facet, "without 'endsolid'", 8},
      {"stl", ascii_facet.substr(0, 60), "file ends", 5},
      {"stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\n",
       "not finite", 5},
      {"stl",
       "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n"
       "endfacet\nendsolid\n",
       "facet with 2 vertices", 6},
      {"stl", "solid s\nendsolid s\n", "no vertices and no faces", 0},
      {"stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 endloop\n", "not a number", 4},
  };
  for (const BadInput& c : cases) {
    const std::string name = std::string("broken.") + c.format;
    SCOPED_TRACE(name + " expecting '" + c.problem + "'");
    try {
      parse_mesh(c.data, c.format, name);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(name), std::string::npos) << what;
      EXPECT_NE(what.find(c.problem), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_EQ(e.line(), c.line) << what;
      if (c.line > 0) {
        EXPECT_NE(what.find("(line " + std::to_string(c.line) + ")"), std::string::npos) << what;
      }
    }
  }
}

TEST(MeshIo, UnknownFormatIsAnOptionError) {
  EXPECT_THROW(parse_mesh("x", "xyz", "a.xyz"), OptionError);
}

TEST_F(MeshIoFiles, FileProblemsRaiseInputErrorNamingTheFile) {
  write_bytes(path("empty.obj"), "");
  write_bytes(path("model.ply"), "ply\n");
  fs::create_directories(path("folder.obj"));
  for (const std::string& file : {path("missing.obj"), path("empty.obj"), path("model.ply"),
                                  path("folder.obj"), path("noextension")}) {
    SCOPED_TRACE(file);
    try {
      read_mesh(file);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  }
}

TEST_F(MeshIoFiles, WriteMeshRejectsOtherExtensionsAndLeavesNothing) {
  try {
    write_mesh(path("out.stl"), awkward_tetrahedron());
    ADD_FAILURE() << "no error";
  } catch (const OptionError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(".obj"), std::string::npos) << what;
    EXPECT_NE(what.find(".off"), std::string::npos) << what;
  }
  EXPECT_EQ(entries(), 0u);
}

TEST_F(MeshIoFiles, FailedWriteLeavesExistingFileByteIdentical) {
  const std::string before = "OFF\n0 0 0\n# original\n";
  write_bytes(path("keep.off"), before);

  Mesh bad = awkward_tetrahedron();
  bad.V[1].y() = std::nan("");
  EXPECT_THROW(write_mesh(path("keep.off"), bad), Error);
  Mesh bad_index = awkward_tetrahedron();
  bad_index.F[0][2] = 4;
  EXPECT_THROW(write_mesh(path("keep.off"), bad_index), Error);
  EXPECT_EQ(read_bytes(path("keep.off")), before);
  EXPECT_EQ(entries(), 1u);  // no temporary left behind
}

TEST_F(MeshIoFiles, WriteIntoMissingFolderIsIoError) {
  try {
    write_mesh(path("no/such/dir/out.obj"), awkward_tetrahedron());
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("folder does not exist"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("out.obj"), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(), 0u);
}

TEST_F(MeshIoFiles, WriteOntoDirectoryLeavesItUntouched) {
  fs::create_directories(path("target.obj"));
  write_bytes(path("target.obj") + "/inside.txt", "inside");
  EXPECT_THROW(write_mesh(path("target.obj"), awkward_tetrahedron()), IoError);
  EXPECT_TRUE(fs::is_directory(path("target.obj")));
  EXPECT_EQ(read_bytes(path("target.obj") + "/inside.txt"), "inside");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(MeshIoFiles, WriteThroughAFileAsFolderIsIoError) {
  write_bytes(path("plain"), "x");
  EXPECT_THROW(write_mesh(path("plain") + "/out.obj", awkward_tetrahedron()), IoError);
  EXPECT_EQ(read_bytes(path("plain")), "x");
}

TEST_F(MeshIoFiles, AtomicWriteReplacesContentAndKeepsMode) {
  write_bytes(path("f.txt"), "old contents that are longer");
  fs::permissions(path("f.txt"),
                  fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  write_file_atomic(path("f.txt"), "new");
  EXPECT_EQ(read_bytes(path("f.txt")), "new");
  EXPECT_EQ(fs::status(path("f.txt")).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(entries(), 1u);

  // A relative path with no folder writes into the current folder.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  write_file_atomic("g.txt", "here");
  fs::current_path(cwd);
  EXPECT_EQ(read_bytes(path("g.txt")), "here");
}

}  // namespace
}  // namespace autocage
