# The viewer. What runs without a window (the script parser, the pipeline worker) is a small
# library of its own so that tests/app can link it; the rest is the GLFW + ImGui executable.
add_library(autocage_app_script STATIC script.cpp worker.cpp picking.cpp frame_stats.cpp
  teach.cpp recorder.cpp)
add_library(autocage::app_script ALIAS autocage_app_script)
target_link_libraries(autocage_app_script
  PUBLIC autocage::core autocage::render
  PRIVATE OpenMP::OpenMP_CXX autocage_warnings)

file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/script.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/worker.cpp ${CMAKE_CURRENT_SOURCE_DIR}/picking.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/frame_stats.cpp ${CMAKE_CURRENT_SOURCE_DIR}/teach.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/recorder.cpp)
add_executable(autocage-viewer ${APP_SOURCES})
target_link_libraries(autocage-viewer PRIVATE autocage::app_script autocage::core autocage::render
  autocage::imgui glfw autocage_warnings)
target_compile_definitions(autocage-viewer PRIVATE
  AUTOCAGE_SOURCE_ASSETS="${PROJECT_SOURCE_DIR}/assets")
