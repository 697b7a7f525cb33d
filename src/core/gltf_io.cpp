// glTF 2.0 reader and writer.
//
// tinygltf parses the JSON (and a GLB's chunks) into its Model and writes one back; the geometry
// is ours. tinygltf checks little of what it parses, so before anything is read every index into
// the model (scene, node, mesh, accessor, buffer view, buffer) is checked against what exists,
// every accessor's last element against the end of its buffer view and every view against its
// buffer, and every position and transform for being finite. A GLB's chunk table is checked by us
// first (tinygltf's own check lets the BIN chunk run 8 bytes past the file's end). tinygltf decodes
// no images here (the loader we give it skips them) and reaches files only through callbacks that
// read regular files in the model's folder, and none when the data came from memory.
//
// Positions are floats in glTF: a mesh written and read back keeps the nearest float to each
// coordinate, exactly.
#include "core/gltf_io.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <vector>

#include "core/errors.h"
#include "core/io_common.h"
#include "core/text_scan.h"

namespace autocage {
namespace {

namespace fs = std::filesystem;
using Mat4 = Eigen::Matrix4d;

constexpr bool kHostLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

// glTF's binary data is little-endian.
template <class T>
T load_le(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  if constexpr (!kHostLittleEndian && sizeof(T) == 2) v = static_cast<T>(__builtin_bswap16(v));
  if constexpr (!kHostLittleEndian && sizeof(T) == 4) v = static_cast<T>(__builtin_bswap32(v));
  return v;
}

template <class T>
void append_le(std::vector<unsigned char>& out, T v) {
  if constexpr (!kHostLittleEndian && sizeof(T) == 4) v = __builtin_bswap32(v);
  const auto* bytes = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), bytes, bytes + sizeof v);
}

// ---------------------------------------------------------------------------------------------
// What tinygltf may touch

// tinygltf's messages, cut to one short line of printable text; a data URI it quotes is cut to
// its head.
std::string one_line(const std::string& message) {
  std::string line;
  size_t base64_run = 0;  // characters copied since "base64,"
  for (char c : message) {
    if (c == '\n' && !line.empty()) break;
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) continue;
    if (base64_run > 0 && (std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/')) {
      if (++base64_run == 12) line += "...";
      if (base64_run >= 12) continue;
    } else {
      base64_run = 0;
    }
    line += c;
    if (line.size() >= 7 && line.compare(line.size() - 7, 7, "base64,") == 0) base64_run = 1;
    if (line.size() >= 200) return line + "...";
  }
  return line.empty() ? std::string("failed") : line;
}

// Images are not decoded: the mesh needs none of them.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

// Files are the folder's regular files (no device, no FIFO), or none for data from memory.
struct Folder {
  std::string path;  // empty: no files
};

bool file_exists(const std::string& path, void* user) {
  std::error_code ec;
  return !static_cast<Folder*>(user)->path.empty() && fs::is_regular_file(path, ec);
}

std::string expand_path(const std::string& path, void*) { return path; }

bool read_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
               void* user) {
  std::error_code ec;
  if (static_cast<Folder*>(user)->path.empty() || !fs::is_regular_file(path, ec)) {
    if (err) *err += "not a readable file: " + path + "\n";
    return false;
  }
  try {
    const FileBytes bytes = read_file_bytes(path);
    out->assign(bytes.data.get(), bytes.data.get() + bytes.size);
  } catch (const Error& e) {
    if (err) *err += std::string(e.what()) + "\n";
    return false;
  }
  return true;
}

bool write_file(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "no files are written\n";
  return false;
}

// The GLB header and chunk table, as the spec lays them out; InputError otherwise.
void check_glb(std::string_view data, const std::string& name) {
  auto word = [&](size_t at) {
    return load_le<uint32_t>(reinterpret_cast<const unsigned char*>(data.data()) + at);
  };
  if (data.size() < 12 || data.substr(0, 4) != "glTF")
    throw InputError(name, "not a GLB file (no 'glTF' magic)");
  if (word(4) != 2)
    throw InputError(name, "GLB version " + std::to_string(word(4)) + " (only 2 is read)");
  if (word(8) != data.size())
    throw InputError(name, "GLB header gives its length as " + std::to_string(word(8)) +
                               " bytes, the file has " + std::to_string(data.size()));
  if (data.size() < 20 || word(16) != 0x4E4F534A)
    throw InputError(name, "GLB has no JSON chunk first");
  const uint64_t json_end = 20 + static_cast<uint64_t>(word(12));
  if (json_end > data.size())
    throw InputError(name, "GLB JSON chunk of " + std::to_string(word(12)) +
                               " bytes runs past the end of the file");
  if (json_end == data.size()) return;
  if (json_end + 8 > data.size())
    throw InputError(name, "GLB ends inside the header of its second chunk");
  const uint64_t bin_length = word(json_end);
  if (json_end + 8 + bin_length > data.size())
    throw InputError(name, "GLB chunk of " + std::to_string(bin_length) +
                               " bytes runs past the end of the file");
}

// The JSON's deepest nesting of arrays and objects: tinygltf turns "extras" into its own values by
// recursion, which a file nested deep enough would run off the stack.
void check_nesting(std::string_view json, const std::string& name) {
  constexpr int kMaxDepth = 128;
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth)
        throw InputError(name, "JSON nested more than " + std::to_string(kMaxDepth) + " deep");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

tinygltf::Model load_model(std::string_view data, GltfContainer container, const std::string& name,
                           const std::string& folder) {
  if (data.size() > std::numeric_limits<unsigned int>::max())
    throw InputError(name, "larger than 4 GB, more than glTF holds");
  std::string_view json = data;
  if (container == GltfContainer::Binary) {
    check_glb(data, name);
    json = data.substr(20,
                       load_le<uint32_t>(reinterpret_cast<const unsigned char*>(data.data()) + 12));
  }
  check_nesting(json, name);

  tinygltf::TinyGLTF loader;
  Folder files{folder};
  loader.SetImageLoader(skip_image, nullptr);
  loader.SetFsCallbacks({file_exists, expand_path, read_file, write_file, &files});
  tinygltf::Model model;
  std::string error, warning;
  bool ok = false;
  try {
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    const auto size = static_cast<unsigned int>(data.size());
    ok = container == GltfContainer::Binary
             ? loader.LoadBinaryFromMemory(&model, &error, &warning, bytes, size, folder)
             : loader.LoadASCIIFromString(&model, &error, &warning, data.data(), size, folder);
  } catch (const std::exception& e) {
    throw InputError(name, "glTF parser: " + one_line(e.what()));
  }
  if (!ok) throw InputError(name, "glTF parser: " + one_line(error));
  return model;
}

// ---------------------------------------------------------------------------------------------
// Accessors

// The elements of an accessor: element i starts at data + i * stride, for i < count.
struct Elements {
  const unsigned char* data = nullptr;
  size_t stride = 0;
  size_t count = 0;
  int component_type = 0;
};

size_t component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

// Accessor `index`, which must be of `type` (TINYGLTF_TYPE_*) and lie wholly in its buffer.
Elements elements_of(const tinygltf::Model& model, int index, int type, const std::string& what,
                     const std::string& name) {
  if (index < 0 || static_cast<size_t>(index) >= model.accessors.size())
    throw InputError(name, what + " accessor " + std::to_string(index) + " does not exist");
  const tinygltf::Accessor& a = model.accessors[index];
  const std::string where = what + " accessor " + std::to_string(index);
  if (a.sparse.isSparse) throw InputError(name, where + " is sparse, which is not supported");
  if (a.type != type) throw InputError(name, where + " is not of the type " + what + " needs");
  const size_t component = component_size(a.componentType);
  if (component == 0)
    throw InputError(name, where + " has component type " + std::to_string(a.componentType));
  if (a.bufferView < 0 || static_cast<size_t>(a.bufferView) >= model.bufferViews.size())
    throw InputError(name, where + " has no buffer view");
  const tinygltf::BufferView& view = model.bufferViews[a.bufferView];
  if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size())
    throw InputError(name, "buffer view " + std::to_string(a.bufferView) + " has no buffer");
  const std::vector<unsigned char>& buffer = model.buffers[view.buffer].data;
  if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset)
    throw InputError(
        name, "buffer view " + std::to_string(a.bufferView) + " runs past the end of its buffer");
  const size_t element = component * static_cast<size_t>(tinygltf::GetNumComponentsInType(a.type));
  const size_t stride = view.byteStride != 0 ? view.byteStride : element;
  if (stride < element)
    throw InputError(name, "buffer view " + std::to_string(a.bufferView) +
                               " has a stride shorter than its elements");
  // The last element ends at byteOffset + (count - 1) * stride + element, within the view.
  if (a.count > 0 && (a.byteOffset > view.byteLength || element > view.byteLength - a.byteOffset ||
                      (a.count - 1) > (view.byteLength - a.byteOffset - element) / stride))
    throw InputError(name, where + " of " + std::to_string(a.count) +
                               " elements runs past the end of its buffer view");
  return {buffer.data() + view.byteOffset + a.byteOffset, stride, a.count, a.componentType};
}

// Element i of a SCALAR accessor of unsigned integers.
uint32_t index_at(const Elements& e, size_t i) {
  const unsigned char* p = e.data + i * e.stride;
  switch (e.component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return load_le<uint16_t>(p);
    default:
      return load_le<uint32_t>(p);
  }
}

// ---------------------------------------------------------------------------------------------
// Scene to mesh

// A node's own transform: its matrix, or translation * rotation * scale.
Mat4 local_transform(const tinygltf::Node& node, int index, const std::string& name) {
  const std::string where = "node " + std::to_string(index);
  auto check = [&](const std::vector<double>& values, size_t size, const char* what) {
    if (!values.empty() && values.size() != size)
      throw InputError(name, where + "'s " + what + " has " + std::to_string(values.size()) +
                                 " numbers, not " + std::to_string(size));
    for (double v : values) {
      if (!std::isfinite(v)) throw InputError(name, where + "'s " + what + " is not finite");
    }
  };
  check(node.matrix, 16, "matrix");
  check(node.translation, 3, "translation");
  check(node.rotation, 4, "rotation");
  check(node.scale, 3, "scale");
  Mat4 m = Mat4::Identity();
  if (!node.matrix.empty()) {
    if (!node.translation.empty() || !node.rotation.empty() || !node.scale.empty())
      throw InputError(name, where + " has both a matrix and a translation, rotation or scale");
    m = Eigen::Map<const Mat4>(node.matrix.data());  // column-major, as glTF stores it
    if (m(3, 0) != 0 || m(3, 1) != 0 || m(3, 2) != 0 || m(3, 3) != 1)
      throw InputError(name, where + "'s matrix is not affine (last row not 0 0 0 1)");
    return m;
  }
  if (!node.scale.empty())
    m.topLeftCorner<3, 3>() =
        Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]).asDiagonal();
  if (!node.rotation.empty()) {
    const Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1],
                               node.rotation[2]);
    if (!(q.norm() > 0)) throw InputError(name, where + "'s rotation is not a rotation");
    m.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix() * m.topLeftCorner<3, 3>();
  }
  if (!node.translation.empty())
    m.topRightCorner<3, 1>() =
        Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]);
  return m;
}

class SceneReader {
 public:
  SceneReader(const tinygltf::Model& model, const std::string& name)
      : model_(model), name_(name), reached_(model.nodes.size(), false) {}

  Mesh read() {
    if (model_.scenes.empty()) throw InputError(name_, "no scene");
    const int scene = model_.defaultScene < 0 ? 0 : model_.defaultScene;
    if (static_cast<size_t>(scene) >= model_.scenes.size())
      throw InputError(name_, "default scene " + std::to_string(scene) + " does not exist");
    // Depth first, each node with its parent's transform; a node reached twice (a cycle, or two
    // parents) is refused, as the spec asks for a forest.
    std::vector<std::pair<int, Mat4>> stack;
    const std::vector<int>& roots = model_.scenes[scene].nodes;
    for (auto root = roots.rbegin(); root != roots.rend(); ++root)
      stack.emplace_back(*root, Mat4::Identity());
    while (!stack.empty()) {
      const auto [index, parent] = stack.back();
      stack.pop_back();
      if (index < 0 || static_cast<size_t>(index) >= model_.nodes.size())
        throw InputError(name_, "node " + std::to_string(index) + " does not exist");
      if (reached_[index])
        throw InputError(
            name_, "node " + std::to_string(index) + " is reached twice (nodes must form a tree)");
      reached_[index] = true;
      const tinygltf::Node& node = model_.nodes[index];
      const Mat4 world = parent * local_transform(node, index, name_);
      if (!world.allFinite())
        throw InputError(name_, "node " + std::to_string(index) + "'s transform overflows");
      if (node.mesh != -1) add_mesh(node.mesh, world);
      // Roots and children are stacked in reverse, so that they are visited in the order listed.
      for (auto child = node.children.rbegin(); child != node.children.rend(); ++child)
        stack.emplace_back(*child, world);
    }
    return std::move(mesh_);
  }

 private:
  void add_mesh(int index, const Mat4& world) {
    if (index < 0 || static_cast<size_t>(index) >= model_.meshes.size())
      throw InputError(name_, "mesh " + std::to_string(index) + " does not exist");
    const tinygltf::Mesh& mesh = model_.meshes[index];
    for (size_t p = 0; p < mesh.primitives.size(); ++p)
      add_primitive(mesh.primitives[p],
                    "mesh " + std::to_string(index) + " primitive " + std::to_string(p), world);
  }

  void add_primitive(const tinygltf::Primitive& primitive, const std::string& where,
                     const Mat4& world) {
    const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    if (mode < TINYGLTF_MODE_POINTS || mode > TINYGLTF_MODE_TRIANGLE_FAN)
      throw InputError(name_, where + " has mode " + std::to_string(mode) + ", not a glTF mode");
    if (mode < TINYGLTF_MODE_TRIANGLES) return;  // points and lines bound no surface
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end())
      throw InputError(name_, where + " has no POSITION attribute");
    const Elements positions =
        elements_of(model_, position->second, TINYGLTF_TYPE_VEC3, "POSITION", name_);
    if (positions.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT)
      throw InputError(name_, where + "'s positions are not floats");
    if (positions.count > static_cast<size_t>(text::kMaxElements) - mesh_.V.size())
      throw InputError(name_, "too many vertices");
    const int base = static_cast<int>(mesh_.V.size());
    for (size_t i = 0; i < positions.count; ++i) {
      const unsigned char* p = positions.data + i * positions.stride;
      const Eigen::Vector4d local(bit_cast_float(p), bit_cast_float(p + 4), bit_cast_float(p + 8),
                                  1.0);
      const Vec3 placed = (world * local).head<3>();
      if (!placed.allFinite())
        throw InputError(name_,
                         where + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
      mesh_.V.push_back(placed);
    }

    // The corners, as indices into the primitive's positions.
    std::vector<uint32_t> corners;
    if (primitive.indices >= 0) {
      const Elements indices =
          elements_of(model_, primitive.indices, TINYGLTF_TYPE_SCALAR, "indices", name_);
      if (indices.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
          indices.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
          indices.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        throw InputError(name_, where + "'s indices are not unsigned integers");
      corners.resize(indices.count);
      for (size_t i = 0; i < indices.count; ++i) {
        corners[i] = index_at(indices, i);
        if (corners[i] >= positions.count)
          throw InputError(name_, where + ": index " + std::to_string(corners[i]) +
                                      " out of range [0, " + std::to_string(positions.count) + ")");
      }
    } else {
      corners.resize(positions.count);
      for (size_t i = 0; i < positions.count; ++i) corners[i] = static_cast<uint32_t>(i);
    }

    // A mirroring transform turns every triangle clockwise; swapping two corners turns it back.
    const bool mirrored = world.topLeftCorner<3, 3>().determinant() < 0;
    auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
      if (mirrored) std::swap(b, c);
      mesh_.F.push_back(
          {base + static_cast<int>(a), base + static_cast<int>(b), base + static_cast<int>(c)});
    };
    const size_t n = corners.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (n % 3 != 0)
        throw InputError(name_,
                         where + " lists " + std::to_string(n) + " corners, not a multiple of 3");
      for (size_t i = 0; i + 2 < n; i += 3) add(corners[i], corners[i + 1], corners[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      // As the spec orders them: every other triangle of a strip turns the other way.
      for (size_t i = 0; i + 2 < n; ++i)
        add(corners[i], corners[i + 1 + i % 2], corners[i + 2 - i % 2]);
    } else {
      for (size_t i = 0; i + 2 < n; ++i) add(corners[i + 1], corners[i + 2], corners[0]);
    }
  }

  static double bit_cast_float(const unsigned char* p) {
    const uint32_t bits = load_le<uint32_t>(p);
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }

  const tinygltf::Model& model_;
  const std::string& name_;
  std::vector<bool> reached_;
  Mesh mesh_;
};

// Extensions without which the geometry cannot be read right.
constexpr const char* kUnreadableExtensions[] = {"KHR_draco_mesh_compression",
                                                 "EXT_meshopt_compression", "KHR_mesh_quantization",
                                                 "EXT_mesh_gpu_instancing"};

}  // namespace

Mesh parse_gltf(std::string_view data, GltfContainer container, const std::string& name,
                const std::string& folder) {
  const tinygltf::Model model = load_model(data, container, name, folder);
  for (const std::string& required : model.extensionsRequired) {
    for (const char* unreadable : kUnreadableExtensions) {
      if (required == unreadable)
        throw InputError(name, "requires the extension " + required + ", which is not supported");
    }
  }
  return finish_mesh(SceneReader(model, name).read(), name);
}

std::string format_gltf(const Mesh& mesh, GltfContainer container) {
  if (mesh.V.empty() || mesh.F.empty()) throw Error("cannot write an empty mesh as glTF");
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "autocage";

  tinygltf::Buffer buffer;
  buffer.data.reserve(12 * mesh.V.size() + 12 * mesh.F.size());
  std::vector<double> min(3, std::numeric_limits<double>::infinity());
  std::vector<double> max(3, -std::numeric_limits<double>::infinity());
  for (const Vec3& p : mesh.V) {
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(p[k]);
      if (!std::isfinite(f)) throw Error("cannot write " + std::to_string(p[k]) + " as a float");
      uint32_t bits;
      std::memcpy(&bits, &f, sizeof bits);
      append_le(buffer.data, bits);
      min[k] = std::min<double>(min[k], f);
      max[k] = std::max<double>(max[k], f);
    }
  }
  for (const Tri& t : mesh.F) {
    for (int v : t) append_le(buffer.data, static_cast<uint32_t>(v));
  }
  model.buffers.push_back(std::move(buffer));

  tinygltf::BufferView positions;
  positions.buffer = 0;
  positions.byteLength = 12 * mesh.V.size();
  positions.target = TINYGLTF_TARGET_ARRAY_BUFFER;
  tinygltf::BufferView indices;
  indices.buffer = 0;
  indices.byteOffset = positions.byteLength;
  indices.byteLength = 12 * mesh.F.size();
  indices.target = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
  model.bufferViews = {positions, indices};

  tinygltf::Accessor position_accessor;
  position_accessor.bufferView = 0;
  position_accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  position_accessor.count = mesh.V.size();
  position_accessor.type = TINYGLTF_TYPE_VEC3;
  position_accessor.minValues = min;  // the spec asks for the bounds of positions
  position_accessor.maxValues = max;
  tinygltf::Accessor index_accessor;
  index_accessor.bufferView = 1;
  index_accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  index_accessor.count = 3 * mesh.F.size();
  index_accessor.type = TINYGLTF_TYPE_SCALAR;
  model.accessors = {position_accessor, index_accessor};

  tinygltf::Primitive primitive;
  primitive.attributes["POSITION"] = 0;
  primitive.indices = 1;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh gltf_mesh;
  gltf_mesh.primitives.push_back(primitive);
  model.meshes.push_back(gltf_mesh);
  tinygltf::Node node;
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  const bool binary = container == GltfContainer::Binary;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/!binary, binary))
    throw Error("glTF writer failed");
  return out.str();
}

}  // namespace autocage
