# taws_planar_arm: the collision back end `planar_arm`, a K-joint planar arm's
# configuration space among circular obstacles. Built only against the SDK.
taws_add_plugin(taws_planar_arm
  SOURCES
    PlanarArm.cpp
    PlanarArmPlugin.cpp
  OUTPUT_DIRECTORY ${TAWS_PLUGIN_BUILD_DIR}
  INSTALL_DESTINATION ${TAWS_PLUGIN_INSTALL_SUBDIR})
if(TARGET taws_warnings)  # the project's warning flags when built in-tree
  target_link_libraries(taws_planar_arm PRIVATE taws_warnings)
endif()
