cmake_minimum_required(VERSION 3.20)
project(autocage VERSION 0.1.0 LANGUAGES C CXX)  # C for glad's gl.c

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AUTOCAGE_WERROR "Treat warnings in the project's own code as errors" OFF)
option(AUTOCAGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AUTOCAGE_BUILD_TESTS "Build the tests" ON)
option(AUTOCAGE_BUILD_BENCH "Build the benchmarks" ON)
option(AUTOCAGE_BUILD_VIEWER "Build the GLFW viewer" ON)
option(AUTOCAGE_BUILD_PYTHON "Build the Python module (pybind11) and the Blender add-on" ON)
option(AUTOCAGE_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only, see scripts/fuzz.sh)" OFF)
option(AUTOCAGE_NATIVE "Compile for the build machine's processor (its vector instructions)" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Warnings for our own targets only (third-party glue stays quiet).
add_library(autocage_warnings INTERFACE)
target_compile_options(autocage_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local)
if(AUTOCAGE_WERROR)
  target_compile_options(autocage_warnings INTERFACE -Werror)
endif()

# Every target alike: Eigen's alignment follows the instruction set, and objects built for two
# sets would disagree on it. No fused multiply-adds: the answers (cages, checks) stay bit for bit
# those of a build for any other x86-64 processor. No AVX-512: it was no faster here than AVX2,
# and GCC 12 warns falsely of uninitialised values in Eigen's AVX-512 code.
if(AUTOCAGE_NATIVE)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-march=native -mno-avx512f -ffp-contract=off")
  check_cxx_source_compiles("int main() { return 0; }" AUTOCAGE_HAS_MARCH_NATIVE)
  unset(CMAKE_REQUIRED_FLAGS)
  if(AUTOCAGE_HAS_MARCH_NATIVE)
    add_compile_options(-march=native -mno-avx512f -ffp-contract=off)
  endif()
endif()

if(AUTOCAGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AUTOCAGE_BUILD_FUZZ)
  # Coverage for libFuzzer plus ASan/UBSan in every target; the fuzz executables add the driver.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -Wno-unknown-warning-option)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Qhull REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)  # Debian's shared libtinygltf: target TinyGLTF::TinyGLTF
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(glm REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
if(AUTOCAGE_BUILD_VIEWER)
  find_package(glfw3 3.3 REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
endif()

# The interpreter of the Python module, of the tests' scripts and of bench/: Debian's by default,
# the one with python3-numpy and the one Blender runs (a python3 earlier on PATH, such as pyenv's,
# may have neither); -DPython3_EXECUTABLE=... picks another.
if(NOT DEFINED Python3_EXECUTABLE)
  if(EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python interpreter")
  else()
    find_program(Python3_EXECUTABLE python3)
  endif()
endif()

add_subdirectory(third_party)
add_subdirectory(src)
if(AUTOCAGE_BUILD_PYTHON)
  add_subdirectory(integrations)
endif()

if(AUTOCAGE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(AUTOCAGE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
