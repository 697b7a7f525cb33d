# Renderer tests: the camera and vertex data without GL, the rest under OSMesa (no display).
file(GLOB RENDER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
autocage_add_test(render_tests SOURCES ${RENDER_TEST_SOURCES} LIBS autocage::render)
# Golden images live in the source tree; AUTOCAGE_UPDATE_GOLDEN=1 rewrites them there.
target_compile_definitions(render_tests PRIVATE
  AUTOCAGE_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  AUTOCAGE_CLI="$<TARGET_FILE:autocage>"
  AUTOCAGE_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(render_tests autocage)
