# The installed prefix on its own (install_test.sh): executables, assets, the Python module and the
# add-on, copied elsewhere and run with the source and build trees hidden.
find_program(XVFB Xvfb)
set(viewer_check)
if(XVFB AND TARGET png_check)
  set(viewer_check ${PROJECT_SOURCE_DIR}/tests/app/with_xvfb.sh $<TARGET_FILE:png_check>)
endif()
add_test(NAME install_prefix
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          $<TARGET_PROPERTY:autocage_python,AUTOCAGE_PYTHON_EXECUTABLE> ${AUTOCAGE_PYTHON_INSTALL_DIR}
          ${viewer_check})
# It starts an X server, as the viewer's tests do: one at a time.
set_tests_properties(install_prefix PROPERTIES TIMEOUT 600 RESOURCE_LOCK xserver
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0;AUTOCAGE_PYTHON_PRELOAD=$<TARGET_PROPERTY:autocage_python,AUTOCAGE_PYTHON_PRELOAD>")
