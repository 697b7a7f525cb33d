// The glTF reader and writer: round trips keep the nearest float to each coordinate, the default
// scene's node transforms compose down the hierarchy, every triangle mode and index type reads,
// external and embedded buffers both work, and malformed files are one-line errors.
#include "core/gltf_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/mesh_io.h"

namespace autocage {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

Mesh awkward_tetrahedron() {
  Mesh m;
  m.V = {Vec3(0.1, 0.2, 0.30000000000000004), Vec3(1.0 / 3.0, -2.0 / 7.0, 1e-300),
         Vec3(5e-30, 1.5e38, -0.0), Vec3(123456789.123456789, -1e-17, 2.5)};
  m.F = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t n = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= static_cast<uint8_t>(bytes[i + 2]);
    out += digits[(n >> 18) & 63];
    out += digits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? digits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? digits[n & 63] : '=';
  }
  return out;
}

template <class T>
void append(std::string& bytes, T v) {
  bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
}

uint32_t load_u32(const std::string& bytes, size_t at) {
  uint32_t v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

// A glTF document built in the test: one buffer, views and accessors added as needed.
struct Gltf {
  json doc = {{"asset", {{"version", "2.0"}}}};
  std::string buffer;

  // Appends `bytes` to the buffer (4-aligned) as a view; its index.
  int view(const std::string& bytes, size_t stride = 0) {
    while (buffer.size() % 4) buffer += '\0';
    json v = {{"buffer", 0}, {"byteOffset", buffer.size()}, {"byteLength", bytes.size()}};
    if (stride) v["byteStride"] = stride;
    buffer += bytes;
    doc["bufferViews"].push_back(v);
    return static_cast<int>(doc["bufferViews"].size()) - 1;
  }
  int accessor(int view, int component, size_t count, const char* type, size_t offset = 0) {
    doc["accessors"].push_back({{"bufferView", view},
                                {"componentType", component},
                                {"count", count},
                                {"type", type},
                                {"byteOffset", offset}});
    return static_cast<int>(doc["accessors"].size()) - 1;
  }
  int positions(const std::vector<Vec3>& points) {
    std::string bytes;
    for (const Vec3& p : points) {
      for (int k = 0; k < 3; ++k) append(bytes, static_cast<float>(p[k]));
    }
    return accessor(view(bytes), 5126, points.size(), "VEC3");
  }
  template <class T>
  int indices(const std::vector<T>& values) {
    std::string bytes;
    for (T v : values) append(bytes, v);
    const int component = sizeof(T) == 1 ? 5121 : sizeof(T) == 2 ? 5123 : 5125;
    return accessor(view(bytes), component, values.size(), "SCALAR");
  }
  // A mesh of one primitive of `points`, indexed by `corners` if there are any; its index.
  template <class T = uint32_t>
  int mesh_of(const std::vector<Vec3>& points, const std::vector<T>& corners = {}, int mode = 4) {
    const int p = positions(points);
    return mesh(p, corners.empty() ? -1 : indices(corners), mode);
  }
  // A mesh of one primitive; its index.
  int mesh(int positions, int indices = -1, int mode = 4) {
    json primitive = {{"attributes", {{"POSITION", positions}}}, {"mode", mode}};
    if (indices >= 0) primitive["indices"] = indices;
    doc["meshes"].push_back({{"primitives", {primitive}}});
    return static_cast<int>(doc["meshes"].size()) - 1;
  }
  int node(json n) {
    doc["nodes"].push_back(n);
    return static_cast<int>(doc["nodes"].size()) - 1;
  }
  void scene(std::vector<int> roots) { doc["scenes"].push_back({{"nodes", roots}}); }
  // The .gltf text, the buffer in a data URI (or at `uri`).
  std::string text(const std::string& uri = "") const {
    json d = doc;
    d["buffers"] = {
        {{"byteLength", buffer.size()},
         {"uri", uri.empty() ? "data:application/octet-stream;base64," + base64(buffer) : uri}}};
    return d.dump();
  }
  std::string glb() const {
    json d = doc;
    d["buffers"] = {{{"byteLength", buffer.size()}}};
    std::string chunk = d.dump();
    while (chunk.size() % 4) chunk += ' ';
    std::string bin = buffer;
    while (bin.size() % 4) bin += '\0';
    std::string out = "glTF";
    append(out, uint32_t{2});
    append(out, static_cast<uint32_t>(12 + 8 + chunk.size() + 8 + bin.size()));
    append(out, static_cast<uint32_t>(chunk.size()));
    append(out, uint32_t{0x4E4F534A});
    out += chunk;
    append(out, static_cast<uint32_t>(bin.size()));
    append(out, uint32_t{0x004E4942});
    return out + bin;
  }
};

Mesh parse_json(const std::string& text) { return parse_mesh(text, "gltf", "m.gltf"); }

// The corners of a square in the z = 0 plane, counter-clockwise seen from +z.
const std::vector<Vec3> kSquare = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};

TEST(GltfIo, RoundTripsKeepTheNearestFloatOfEachCoordinate) {
  const Mesh m = awkward_tetrahedron();
  for (GltfContainer c : {GltfContainer::Json, GltfContainer::Binary}) {
    const Mesh back = parse_gltf(format_gltf(m, c), c, "t", "");
    ASSERT_EQ(back.V.size(), m.V.size());
    for (size_t i = 0; i < m.V.size(); ++i) {
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(back.V[i][k], static_cast<double>(static_cast<float>(m.V[i][k])));
    }
    EXPECT_EQ(back.F, m.F);
    // A second trip changes nothing: float values come back exactly.
    const Mesh again = parse_gltf(format_gltf(back, c), c, "t", "");
    EXPECT_EQ(again.V, back.V);
  }
  EXPECT_EQ(format_mesh(m, "glb").substr(0, 4), "glTF");
  Mesh too_large = m;
  too_large.V[0].x() = 1e300;
  EXPECT_THROW(format_gltf(too_large, GltfContainer::Binary), Error);
}

TEST(GltfIo, NodeTransformsComposeDownTheHierarchy) {
  Gltf g;
  const int square = g.mesh_of<uint16_t>(kSquare, {0, 1, 2, 0, 2, 3});
  // child: scale 2 then a quarter turn about z then up 5; its parent moves it 10 along x by a
  // matrix (column-major).
  const double s = std::sqrt(0.5);
  const int child = g.node({{"mesh", square},
                            {"scale", {2, 2, 2}},
                            {"rotation", {0, 0, s, s}},
                            {"translation", {0, 0, 5}}});
  g.node({{"children", {child}}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 10, 0, 0, 1}}});
  g.scene({1});
  const Mesh m = parse_json(g.text());
  ASSERT_EQ(m.V.size(), 4u);
  const Vec3 expected[4] = {Vec3(10, 0, 5), Vec3(10, 2, 5), Vec3(8, 2, 5), Vec3(8, 0, 5)};
  for (int i = 0; i < 4; ++i) EXPECT_LT((m.V[i] - expected[i]).norm(), 1e-12) << i;
  EXPECT_EQ(m.F, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}}));
}

TEST(GltfIo, ReadsTheDefaultSceneOrSceneZero) {
  Gltf g;
  const int square = g.mesh_of<uint8_t>(kSquare, {0, 1, 2, 0, 2, 3});
  g.node({{"mesh", square}});
  g.node({{"mesh", square}, {"translation", {0, 0, 1}}});
  g.scene({0});
  g.scene({0, 1});
  EXPECT_EQ(parse_json(g.text()).F.size(), 2u);  // no "scene": scene 0
  g.doc["scene"] = 1;
  const Mesh both = parse_json(g.text());
  // Each node brings its own copy of the mesh's vertices.
  EXPECT_EQ(both.V.size(), 8u);
  EXPECT_EQ(both.F[2], (Tri{4, 5, 6}));
  EXPECT_EQ(both.V[4], Vec3(0, 0, 1));
}

TEST(GltfIo, ReadsEveryTriangleModeIndexedOrNot) {
  // Two triangles of the square as a list without indices, a strip and a fan: all three give the
  // square's two counter-clockwise triangles, in the spec's order.
  const std::vector<Vec3> list = {kSquare[0], kSquare[1], kSquare[2],
                                  kSquare[0], kSquare[2], kSquare[3]};
  const std::vector<Vec3> strip = {kSquare[1], kSquare[2], kSquare[0], kSquare[3]};
  Gltf g;
  g.node({{"mesh", g.mesh_of(list)}});
  g.node({{"mesh", g.mesh_of(strip, {}, 5)}});
  g.node({{"mesh", g.mesh_of<uint32_t>(kSquare, {0, 1, 2, 3}, 6)}});
  g.node({{"mesh", g.mesh_of<uint32_t>(kSquare, {0, 1, 2}, 1)}});  // lines
  g.scene({0, 1, 2, 3});
  const Mesh m = parse_json(g.text());
  EXPECT_EQ(m.V.size(), 14u);  // the lines bring none
  ASSERT_EQ(m.F.size(), 6u);
  EXPECT_EQ(m.F[0], (Tri{0, 1, 2}));
  EXPECT_EQ(m.F[2], (Tri{6, 7, 8}));     // strip: v0 v1 v2
  EXPECT_EQ(m.F[3], (Tri{7, 9, 8}));     // then v1 v3 v2, turned back
  EXPECT_EQ(m.F[4], (Tri{11, 12, 10}));  // fan: v1 v2 v0
  for (int f = 0; f < 6; ++f) EXPECT_GT(face_normal(m, f).z(), 0.99) << f;
}

TEST(GltfIo, AMirroringTransformKeepsTrianglesCounterClockwise) {
  Gltf g;
  const int square = g.mesh_of<uint16_t>(kSquare, {0, 1, 2, 0, 2, 3});
  g.node({{"mesh", square}, {"scale", {-1, 1, 1}}});
  g.scene({0});
  const Mesh m = parse_json(g.text());
  EXPECT_EQ(m.V[1], Vec3(-1, 0, 0));
  for (int f = 0; f < 2; ++f) EXPECT_GT(face_normal(m, f).z(), 0.99) << f;
}

TEST(GltfIo, ReadsInterleavedAndOffsetData) {
  // Positions interleaved with normals (stride 24), starting 24 bytes into the view.
  std::string bytes(24, '\0');
  for (const Vec3& p : kSquare) {
    for (int k = 0; k < 3; ++k) append(bytes, static_cast<float>(p[k]));
    for (int k = 0; k < 3; ++k) append(bytes, 0.5f);
  }
  Gltf g;
  const int view = g.view(bytes, 24);
  const int positions = g.accessor(view, 5126, 4, "VEC3", 24);
  const int indices = g.indices<uint8_t>({0, 1, 2, 0, 2, 3});
  g.node({{"mesh", g.mesh(positions, indices)}});
  g.scene({0});
  EXPECT_EQ(parse_json(g.text()).V, kSquare);
}

class GltfFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("autocage_gltf_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path(name), std::ios::binary) << bytes;
  }
  fs::path dir_;
};

TEST_F(GltfFiles, ReadsExternalBuffersBesideTheFileAndWritesAtomically) {
  Gltf g;
  g.node({{"mesh", g.mesh_of<uint16_t>(kSquare, {0, 1, 2, 0, 2, 3})}});
  g.scene({0});
  write("square.bin", g.buffer);
  write("square.gltf", g.text("square.bin"));
  EXPECT_EQ(read_mesh(path("square.gltf")).V, kSquare);
  // From memory there is no folder to read it from.
  EXPECT_THROW(parse_json(g.text("square.bin")), InputError);

  const Mesh m = awkward_tetrahedron();
  write_mesh(path("out.gltf"), m);
  write_mesh(path("out.GLB"), m);
  EXPECT_EQ(read_mesh(path("out.gltf")).V, read_mesh(path("out.GLB")).V);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), {}), 4);  // no temporaries left
}

TEST_F(GltfFiles, MalformedFilesAreOneLineErrors) {
  Gltf good;
  const int square = good.mesh_of<uint16_t>(kSquare, {0, 1, 2, 0, 2, 3});
  good.node({{"mesh", square}});
  good.scene({0});
  ASSERT_EQ(parse_json(good.text()).F.size(), 2u);

  auto edited = [&](auto change) {
    Gltf g = good;
    change(g);
    return g.text();
  };
  std::string nan_buffer = good.buffer;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan_buffer[16], &nan, sizeof nan);
  Gltf nan_gltf = good;
  nan_gltf.buffer = nan_buffer;
  const std::string glb = good.glb();
  std::string glb_long = glb;
  const uint32_t wrong = static_cast<uint32_t>(glb.size() + 4);
  std::memcpy(&glb_long[8], &wrong, 4);
  std::string glb_chunk = glb;
  const uint32_t chunk = 1000;
  std::memcpy(&glb_chunk[12], &chunk, 4);
  std::string glb_version = glb;
  glb_version[4] = 1;
  // A BIN chunk whose length runs 8 bytes past the end: tinygltf's own check lets it through.
  std::string glb_bin = glb;
  const size_t bin_header = 20 + load_u32(glb, 12);
  const uint32_t bin_over = load_u32(glb, bin_header) + 4;
  std::memcpy(&glb_bin[bin_header], &bin_over, 4);

  struct Case {
    const char* what;
    std::string data;
    const char* format;
    const char* problem;
  };
  const Case cases[] = {
      {"bad JSON", "{\"asset\": {\"version\": \"2.0\"},,}", "gltf", "glTF parser"},
      {"not JSON", "solid cube", "gltf", "glTF parser"},
      {"missing buffer file", good.text("missing.bin"), "gltf", "missing.bin"},
      {"no scene", edited([](Gltf& g) { g.doc.erase("scenes"); }), "gltf", "no scene"},
      {"default scene out of range", edited([](Gltf& g) { g.doc["scene"] = 3; }), "gltf",
       "default scene 3 does not exist"},
      {"node out of range", edited([](Gltf& g) { g.doc["scenes"][0]["nodes"] = {7}; }), "gltf",
       "node 7 does not exist"},
      {"node cycle", edited([](Gltf& g) { g.doc["nodes"][0]["children"] = {0}; }), "gltf",
       "node 0 is reached twice"},
      {"mesh out of range", edited([](Gltf& g) { g.doc["nodes"][0]["mesh"] = 4; }), "gltf",
       "mesh 4 does not exist"},
      {"accessor out of range",
       edited([](Gltf& g) { g.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9; }),
       "gltf", "POSITION accessor 9 does not exist"},
      {"accessor past its view", edited([](Gltf& g) { g.doc["accessors"][0]["count"] = 5; }),
       "gltf", "POSITION accessor 0 of 5 elements runs past the end of its buffer view"},
      {"accessor offset past its view",
       edited([](Gltf& g) { g.doc["accessors"][1]["byteOffset"] = 1u << 31; }), "gltf",
       "runs past the end of its buffer view"},
      {"view past its buffer", edited([](Gltf& g) { g.doc["bufferViews"][1]["byteLength"] = 99; }),
       "gltf", "buffer view 1 runs past the end of its buffer"},
      {"index out of range", edited([](Gltf& g) {
         g.doc["meshes"][0]["primitives"][0]["indices"] = g.indices<uint16_t>({0, 1, 4});
       }),
       "gltf", "index 4 out of range [0, 4)"},
      {"indices not a multiple of 3", edited([](Gltf& g) {
         g.doc["meshes"][0]["primitives"][0]["indices"] = g.indices<uint16_t>({0, 1, 2, 3});
       }),
       "gltf", "lists 4 corners, not a multiple of 3"},
      {"float indices", edited([](Gltf& g) {
         g.doc["accessors"][1]["componentType"] = 5126;
         g.doc["accessors"][1]["count"] = 3;
       }),
       "gltf", "indices are not unsigned integers"},
      {"positions not VEC3", edited([](Gltf& g) { g.doc["accessors"][0]["type"] = "VEC2"; }),
       "gltf", "not of the type POSITION needs"},
      {"sparse positions", edited([](Gltf& g) {
         g.doc["accessors"][0]["sparse"] = {
             {"count", 1},
             {"indices", {{"bufferView", 1}, {"componentType", 5123}}},
             {"values", {{"bufferView", 0}}}};
       }),
       "gltf", "sparse"},
      {"no POSITION", edited([](Gltf& g) {
         g.doc["meshes"][0]["primitives"][0]["attributes"] = {{"NORMAL", 0}};
       }),
       "gltf", "has no POSITION attribute"},
      {"bad mode", edited([](Gltf& g) { g.doc["meshes"][0]["primitives"][0]["mode"] = 9; }), "gltf",
       "has mode 9"},
      {"NaN position", nan_gltf.text(), "gltf", "vertex 1 has a non-finite coordinate"},
      {"transform overflow", edited([](Gltf& g) {
         g.doc["nodes"][0] = {{"scale", {1e200, 1e200, 1e200}}, {"children", {1}}};
         g.node({{"mesh", 0}, {"scale", {1e200, 1e200, 1e200}}});
       }),
       "gltf", "node 1's transform overflows"},
      {"short matrix", edited([](Gltf& g) {
         g.doc["nodes"][0]["matrix"] = {1, 0, 0};
       }),
       "gltf", "matrix has 3 numbers, not 16"},
      {"projective matrix", edited([](Gltf& g) {
         g.doc["nodes"][0]["matrix"] = {1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
       }),
       "gltf", "not affine"},
      {"draco required", edited([](Gltf& g) {
         g.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
         g.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
       }),
       "gltf", "requires the extension KHR_draco_mesh_compression"},
      {"deep nesting", edited([](Gltf& g) {
         json deep = json::array();
         for (int i = 0; i < 1000; ++i) deep = json::array({deep});
         g.doc["extras"] = deep;
       }),
       "gltf", "JSON nested more than 128 deep"},
      {"wrong magic", "glTf" + glb.substr(4), "glb", "no 'glTF' magic"},
      {"text as GLB", good.text(), "glb", "no 'glTF' magic"},
      {"truncated GLB", glb.substr(0, glb.size() - 8), "glb", "gives its length as"},
      {"GLB length", glb_long, "glb", "gives its length as"},
      {"GLB version", glb_version, "glb", "GLB version 1"},
      {"GLB JSON chunk past the end", glb_chunk, "glb", "runs past the end of the file"},
      {"GLB BIN chunk past the end", glb_bin, "glb", "runs past the end of the file"},
      {"empty scene", edited([](Gltf& g) { g.doc["scenes"][0]["nodes"] = json::array(); }), "gltf",
       "no vertices and no faces"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      parse_mesh(c.data, c.format, std::string("broken.") + c.format);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(std::string("broken.") + c.format + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(c.problem), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace autocage
