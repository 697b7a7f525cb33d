# The Blender add-on (3.4 and later): the folder autocage_blender/, zipped as Blender's "Install
# add-on" takes it into build/integrations/blender/autocage_blender.zip, and installed as that zip
# to share/autocage/blender/.
include(GNUInstallDirs)
file(GLOB ADDON_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/autocage_blender/*.py)
set(ADDON_ZIP ${CMAKE_CURRENT_BINARY_DIR}/autocage_blender.zip)
add_custom_command(OUTPUT ${ADDON_ZIP}
  COMMAND ${CMAKE_COMMAND} -E rm -f ${ADDON_ZIP}
  COMMAND ${CMAKE_COMMAND} -E tar cf ${ADDON_ZIP} --format=zip -- ${ADDON_FILES}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  DEPENDS ${ADDON_FILES}
  COMMENT "Zipping the Blender add-on")
add_custom_target(autocage_blender_addon ALL DEPENDS ${ADDON_ZIP})
install(FILES ${ADDON_ZIP} DESTINATION ${CMAKE_INSTALL_DATADIR}/autocage/blender COMPONENT blender)
