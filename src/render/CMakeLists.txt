# The OpenGL 3.3 core renderer: draws into whatever context is current. Links core.
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(autocage_render STATIC ${RENDER_SOURCES})
add_library(autocage::render ALIAS autocage_render)
target_link_libraries(autocage_render
  PUBLIC autocage::core glm::glm glad PkgConfig::OSMESA
  PRIVATE PkgConfig::STB autocage_warnings)
target_compile_definitions(autocage_render PUBLIC GLM_FORCE_CXX17
  PRIVATE AUTOCAGE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")
