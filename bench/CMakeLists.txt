file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(autocage_bench ${BENCH_SOURCES})
target_link_libraries(autocage_bench PRIVATE autocage::core benchmark::benchmark_main autocage_warnings)
target_compile_definitions(autocage_bench PRIVATE AUTOCAGE_ASSETS="${PROJECT_SOURCE_DIR}/assets")
