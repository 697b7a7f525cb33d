# The viewer's tests: the script parser and the pipeline worker as GoogleTest, and the real viewer run
# under Xvfb by viewer_test.cmake, which writes a script, runs it and checks what it left behind.
autocage_add_test(app_tests SOURCES script_test.cpp worker_test.cpp picking_test.cpp
  frame_stats_test.cpp teach_test.cpp
  LIBS autocage::app_script)

if(NOT TARGET autocage-viewer)
  return()
endif()

# Checks PNGs: each one not blank, and (with --distinct) every pair different.
add_executable(png_check png_check.cpp)
target_link_libraries(png_check PRIVATE PkgConfig::STB autocage_warnings)

# Compares two meshes (same counts and faces; positions the same or moved).
add_executable(mesh_check mesh_check.cpp)
target_link_libraries(mesh_check PRIVATE autocage::core autocage_warnings)

find_program(XVFB Xvfb)
if(NOT XVFB)
  message(STATUS "Xvfb not found: the viewer's window tests are skipped")
  return()
endif()

# ffprobe (Debian's ffmpeg) reads the recordings back; without it only their PNG frames are checked.
find_program(FFPROBE ffprobe)
if(NOT FFPROBE)
  set(FFPROBE "")
endif()

foreach(name walkthrough bad_model failing_command must_show bad_script deform deform_errors
    fps decimation teach teach_decimation teach_errors record)
  add_test(NAME viewer_${name}
    COMMAND ${CMAKE_COMMAND}
      -DCASE=${name}
      -DVIEWER=$<TARGET_FILE:autocage-viewer>
      -DPNG_CHECK=$<TARGET_FILE:png_check>
      -DMESH_CHECK=$<TARGET_FILE:mesh_check>
      -DWITH_XVFB=${CMAKE_CURRENT_SOURCE_DIR}/with_xvfb.sh
      -DFFPROBE=${FFPROBE}
      -DASSETS=${AUTOCAGE_ASSETS}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/viewer_${name}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.cmake)
  # One X server at a time: the viewer's frame times stay apart from one another's.
  set_tests_properties(viewer_${name} PROPERTIES RESOURCE_LOCK xserver TIMEOUT 600
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endforeach()

# The frame-rate benchmark runs (a few frames of a small model): it measures, it does not assert.
if(Python3_EXECUTABLE)
  add_test(NAME viewer_fps_bench
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/viewer_fps.py --frames 10 --levels 0
      --size 640x480 --build ${CMAKE_BINARY_DIR})
  set_tests_properties(viewer_fps_bench PROPERTIES RESOURCE_LOCK xserver TIMEOUT 600
    PASS_REGULAR_EXPRESSION "vertex picked, distance overlay [|] [0-9]"
    FAIL_REGULAR_EXPRESSION "failed|Traceback")
endif()
