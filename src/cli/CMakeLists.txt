file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(autocage ${CLI_SOURCES})
target_link_libraries(autocage PRIVATE autocage::core autocage::render autocage_warnings)
