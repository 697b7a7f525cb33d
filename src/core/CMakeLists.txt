# The geometry library: Eigen, qhull, tinyobjloader, tinygltf, nlohmann_json. No GL.
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(autocage_core STATIC ${CORE_SOURCES})
add_library(autocage::core ALIAS autocage_core)
target_include_directories(autocage_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(autocage_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE Qhull::qhullcpp tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF OpenMP::OpenMP_CXX autocage_warnings)
