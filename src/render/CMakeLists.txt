# The OpenGL 3.3 core renderer: draws into whatever context is current. Links core.
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB SHADER_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)

# The shaders become string literals in a generated source file (no run-time path lookup).
set(EMBEDDED_SHADERS ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
set(EMBED_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake)
add_custom_command(
  OUTPUT ${EMBEDDED_SHADERS}
  COMMAND ${CMAKE_COMMAND} "-DOUTPUT=${EMBEDDED_SHADERS}" "-DSHADERS=${SHADER_SOURCES}"
          -P ${EMBED_SCRIPT}
  DEPENDS ${SHADER_SOURCES} ${EMBED_SCRIPT}
  COMMENT "Embedding shaders/*.glsl"
  VERBATIM)

add_library(autocage_render STATIC ${RENDER_SOURCES} ${EMBEDDED_SHADERS})
add_library(autocage::render ALIAS autocage_render)
# OSMesa is opened at run time (headless.cpp): only its header is needed here.
target_link_libraries(autocage_render
  PUBLIC autocage::core glm::glm glad
  PRIVATE PkgConfig::STB autocage_warnings ${CMAKE_DL_LIBS})
target_include_directories(autocage_render
  PRIVATE $<TARGET_PROPERTY:PkgConfig::OSMESA,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(autocage_render PUBLIC GLM_FORCE_CXX17)
