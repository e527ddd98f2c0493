# taws_grid_layer: grey image layers registered to the map (activity and
# preference). Built only against the SDK, as a third party would.
taws_add_plugin(taws_grid_layer
  SOURCES
    GridLayer.cpp
    GridLayerPlugin.cpp
  OUTPUT_DIRECTORY ${TAWS_PLUGIN_BUILD_DIR}
  INSTALL_DESTINATION ${TAWS_PLUGIN_INSTALL_SUBDIR})
if(TARGET taws_warnings)  # the project's warning flags when built in-tree
  target_link_libraries(taws_grid_layer PRIVATE taws_warnings)
endif()
