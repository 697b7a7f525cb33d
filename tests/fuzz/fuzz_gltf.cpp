// libFuzzer target: parse_mesh on arbitrary bytes as glTF JSON (.gltf; external buffers are refused from memory).
#include "fuzz_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  autocage::fuzz_parse_mesh(data, size, "gltf");
  return 0;
}
