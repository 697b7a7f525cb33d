// libFuzzer target: parse_mesh on arbitrary bytes as PLY (ASCII or binary, as its header says).
#include "fuzz_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  autocage::fuzz_parse_mesh(data, size, "ply");
  return 0;
}
