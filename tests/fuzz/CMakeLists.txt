# libFuzzer targets for the mesh readers and the JSON parameter parser; configured only with AUTOCAGE_BUILD_FUZZ=ON and clang
# (the top-level CMakeLists instruments everything with -fsanitize=fuzzer-no-link,address,undefined).
# Run them with scripts/fuzz.sh.
foreach(format obj off stl ply gltf glb params)
  add_executable(fuzz_${format} fuzz_${format}.cpp)
  target_link_libraries(fuzz_${format} PRIVATE autocage::core autocage_warnings)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
