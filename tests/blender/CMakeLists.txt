# The Blender add-on, headless (blender -b needs no display), on the zip the build makes, when
# Blender is installed. Blender's user folders point into the build so that the test neither
# reads nor writes the user's.
find_program(BLENDER_EXECUTABLE blender)
if(NOT BLENDER_EXECUTABLE)
  message(STATUS "blender not found: the add-on's test (blender_addon) is left out")
  return()
endif()
set(user ${CMAKE_CURRENT_BINARY_DIR}/blender-user)
add_test(NAME blender_addon
  COMMAND ${BLENDER_EXECUTABLE} -b --factory-startup --python-exit-code 1
          --python ${CMAKE_CURRENT_SOURCE_DIR}/test_addon.py --
          ${PROJECT_BINARY_DIR}/integrations/blender/autocage_blender.zip
          $<TARGET_FILE:autocage> ${PROJECT_BINARY_DIR}/python)
set_tests_properties(blender_addon PROPERTIES
  TIMEOUT 300
  ENVIRONMENT "BLENDER_USER_CONFIG=${user}/config;BLENDER_USER_SCRIPTS=${user}/scripts;BLENDER_USER_DATAFILES=${user}/datafiles;LD_PRELOAD=$<TARGET_PROPERTY:autocage_python,AUTOCAGE_PYTHON_PRELOAD>")
if(AUTOCAGE_SANITIZE)
  set_property(TEST blender_addon APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
