# taws_rcll_machine: RoboCup Logistics League machines as activities (put at
# the input side, pick at the output side). Built only against the SDK.
taws_add_plugin(taws_rcll_machine
  SOURCES
    RcllMachinePlugin.cpp
  OUTPUT_DIRECTORY ${TAWS_PLUGIN_BUILD_DIR}
  INSTALL_DESTINATION ${TAWS_PLUGIN_INSTALL_SUBDIR})
if(TARGET taws_warnings)  # the project's warning flags when built in-tree
  target_link_libraries(taws_rcll_machine PRIVATE taws_warnings)
endif()
