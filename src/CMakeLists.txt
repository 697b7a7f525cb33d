add_subdirectory(core)
add_subdirectory(render)
add_subdirectory(cli)
if(AUTOCAGE_BUILD_VIEWER)
  add_subdirectory(app)
endif()
if(AUTOCAGE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# cmake --install: the executables to bin/ and the sample models to share/autocage/assets/
# (where the viewer looks for its default model); the Python module and the Blender add-on
# install themselves (src/python, integrations/blender). The shaders need no install: they are
# compiled into the executables (src/render/embed_shaders.cmake). tests/install runs a copy of
# the prefix with the source and build trees hidden.
include(GNUInstallDirs)
install(TARGETS autocage RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(AUTOCAGE_BUILD_VIEWER)
  install(TARGETS autocage-viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/autocage/assets)
