file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(autocage_bench ${BENCH_SOURCES})
target_link_libraries(autocage_bench PRIVATE autocage::core benchmark::benchmark_main autocage_warnings)
target_compile_definitions(autocage_bench PRIVATE AUTOCAGE_ASSETS="${PROJECT_SOURCE_DIR}/assets")

# CGAL's alpha wrapping as a reference for bench/quality.py and bench/scaling.py. Optional: when
# CGAL is not installed the benchmarks run without it and nothing else changes. It takes minutes
# to compile, so it is built only on request:
#   cmake --build build --target autocage_alpha_wrap
find_package(CGAL QUIET)
if(CGAL_FOUND)
  message(STATUS "CGAL ${CGAL_VERSION} found: autocage_alpha_wrap can be built "
                 "(cmake --build build --target autocage_alpha_wrap)")
  add_executable(autocage_alpha_wrap EXCLUDE_FROM_ALL alpha_wrap.cpp)
  target_link_libraries(autocage_alpha_wrap PRIVATE autocage::core CGAL::CGAL autocage_warnings)
else()
  message(STATUS "CGAL not found: skipping autocage_alpha_wrap (bench tables omit alpha wrapping)")
endif()
