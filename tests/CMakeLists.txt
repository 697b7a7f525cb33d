# One test executable per folder; each folder's CMakeLists declares its own tests.
include(GoogleTest)
set(AUTOCAGE_ASSETS ${PROJECT_SOURCE_DIR}/assets)

# autocage_add_test(NAME SOURCES... LIBS ...): a GoogleTest executable registered with ctest.
function(autocage_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main autocage_warnings)
  target_compile_definitions(${name} PRIVATE AUTOCAGE_ASSETS="${AUTOCAGE_ASSETS}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(render)
add_subdirectory(cli)
if(AUTOCAGE_BUILD_VIEWER)
  add_subdirectory(app)
endif()

if(AUTOCAGE_BUILD_PYTHON)
  add_subdirectory(python)
  add_subdirectory(blender)
  add_subdirectory(install)
endif()

if(AUTOCAGE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
