# The Python module's pytest suite, run by the interpreter the module was built for, against
# build/python, the assets and the `autocage` executable (which its cages are compared with).
add_test(NAME python_module
  COMMAND $<TARGET_PROPERTY:autocage_python,AUTOCAGE_PYTHON_EXECUTABLE> -m pytest -q
          -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_module PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;AUTOCAGE_EXE=$<TARGET_FILE:autocage>;AUTOCAGE_ASSETS=${AUTOCAGE_ASSETS};LD_PRELOAD=$<TARGET_PROPERTY:autocage_python,AUTOCAGE_PYTHON_PRELOAD>"
  TIMEOUT 600)
if(AUTOCAGE_SANITIZE)
  # The interpreter's own allocations outlive it: no leak report.
  set_property(TEST python_module APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
