# Writes OUTPUT, a C++ file that holds every file in SHADERS (a ;-list) as a string literal, so
# the binaries need no shader files at run time. Run with cmake -DOUTPUT=... -DSHADERS=... -P.
set(entries "")
foreach(path IN LISTS SHADERS)
  get_filename_component(name ${path} NAME)
  string(REGEX REPLACE "\\.glsl$" "" name ${name})
  file(READ ${path} source)
  string(FIND "${source}" ")glsl\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${path} contains the raw-string delimiter )glsl\"")
  endif()
  string(APPEND entries "    {\"${name}\", R\"glsl(${source})glsl\"},\n")
endforeach()
set(text "// Generated from shaders/*.glsl by src/render/embed_shaders.cmake; do not edit.
#include <cstring>

#include \"render/shaders.h\"

namespace autocage::render {

namespace {
struct Entry {
  const char* name;
  const char* source;
};
constexpr Entry kShaders[] = {
${entries}};
}  // namespace

const char* find_shader(const char* name) {
  for (const Entry& e : kShaders) {
    if (std::strcmp(e.name, name) == 0) return e.source;
  }
  return nullptr;
}

}  // namespace autocage::render
")
# Rewrite only on change so an unrelated reconfigure does not rebuild the library.
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
  if(old STREQUAL text)
    return()
  endif()
endif()
file(WRITE ${OUTPUT} "${text}")
