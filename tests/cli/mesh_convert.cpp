// mesh_convert IN OUT [--ply ascii|le|be] [--float]: reads IN and writes OUT with the project's own
// readers and writers, for the CLI tests that need a model in another format. --ply chooses the
// PLY encoding (write_mesh writes binary little-endian); --float rounds every coordinate to the
// nearest float first, as glTF holds them. Exit 2 with the error on stderr if IN cannot be read.
#include <cstdio>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/mesh_io.h"
#include "core/ply_io.h"

int main(int argc, char** argv) {
  using namespace autocage;
  if (argc < 3) {
    std::fprintf(stderr, "usage: mesh_convert IN OUT [--ply ascii|le|be] [--float]\n");
    return 2;
  }
  std::string encoding;
  bool to_float = false;
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--ply" && i + 1 < argc) {
      encoding = argv[++i];
    } else if (arg == "--float") {
      to_float = true;
    } else {
      std::fprintf(stderr, "mesh_convert: unknown argument '%s'\n", arg.c_str());
      return 2;
    }
  }
  try {
    Mesh mesh = read_mesh(argv[1]);
    if (to_float) {
      // Through an array of floats: rounded in place, GCC 12 (-O3 -march=native) left the x and
      // y of the bunny's last vertices as they were.
      std::vector<float> rounded;
      for (const Vec3& p : mesh.V) {
        rounded.insert(rounded.end(), {float(p.x()), float(p.y()), float(p.z())});
      }
      for (size_t i = 0; i < mesh.V.size(); ++i) {
        mesh.V[i] = Vec3(rounded[3 * i], rounded[3 * i + 1], rounded[3 * i + 2]);
      }
    }
    if (encoding.empty()) {
      write_mesh(argv[2], mesh);
    } else {
      const PlyEncoding e = encoding == "ascii" ? PlyEncoding::Ascii
                            : encoding == "be"  ? PlyEncoding::BinaryBigEndian
                                                : PlyEncoding::BinaryLittleEndian;
      write_file_atomic(argv[2], format_ply(mesh, e));
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
