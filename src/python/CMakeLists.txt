# The Python package `autocage`: the extension autocage._autocage (pybind11; NumPy arrays in and
# out, the core underneath) and its __init__.py. Built into build/python/autocage/
# (PYTHONPATH=build/python imports it) and installed to AUTOCAGE_PYTHON_INSTALL_DIR under the
# prefix (below).
# Its interpreter is Python3_EXECUTABLE (the top-level CMakeLists.txt says which).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# Where `cmake --install` puts the module, under the prefix: lib/pythonX.Y/site-packages (the
# posix_prefix scheme), or lib/pythonX.Y/dist-packages for Debian's interpreter, which has that
# folder on its path under /usr and /usr/local (so Debian's python3 and Blender import it from
# there without PYTHONPATH).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print('deb_system' in sysconfig.get_scheme_names())"
  OUTPUT_VARIABLE AUTOCAGE_DEBIAN_PYTHON OUTPUT_STRIP_TRAILING_WHITESPACE)
if(AUTOCAGE_DEBIAN_PYTHON STREQUAL "True")
  set(packages dist-packages)
else()
  set(packages site-packages)
endif()
set(AUTOCAGE_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${packages}"
    CACHE STRING "Where `cmake --install` puts the Python module, relative to the prefix")

# A shared object can only take position-independent code, so the core is built that way; the
# executables that link it too are unaffected (no semantic interposition: calls inside the library
# are bound and inlined as in an executable).
set_target_properties(autocage_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(autocage_core PRIVATE -fno-semantic-interposition)

pybind11_add_module(autocage_python NO_EXTRAS module.cpp arrays.cpp generate_cage.cpp)
target_link_libraries(autocage_python PRIVATE autocage::core autocage_warnings)
target_compile_definitions(autocage_python PRIVATE AUTOCAGE_VERSION="${PROJECT_VERSION}")
set_target_properties(autocage_python PROPERTIES
  OUTPUT_NAME _autocage
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/autocage)
configure_file(autocage/__init__.py ${PROJECT_BINARY_DIR}/python/autocage/__init__.py COPYONLY)
install(TARGETS autocage_python LIBRARY DESTINATION ${AUTOCAGE_PYTHON_INSTALL_DIR}/autocage
        COMPONENT python)
install(FILES autocage/__init__.py DESTINATION ${AUTOCAGE_PYTHON_INSTALL_DIR}/autocage
        COMPONENT python)
# The interpreter, for the tests (tests/python) to run.
set_target_properties(autocage_python PROPERTIES AUTOCAGE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE})
# Built with the sanitizers, the extension needs the ASan runtime loaded before anything else,
# which an interpreter built without it does not do: the tests that load the module into one
# (Python, Blender) preload it, and the C++ runtime with it, whose exceptions the ASan runtime
# intercepts only if it finds the C++ runtime loaded when it starts.
set(preload "")
if(AUTOCAGE_SANITIZE)
  foreach(runtime libasan.so libstdc++.so.6)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime}
                    OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
    get_filename_component(path ${path} REALPATH)
    string(APPEND preload "${path}:")
  endforeach()
endif()
set_target_properties(autocage_python PROPERTIES AUTOCAGE_PYTHON_PRELOAD "${preload}")
