# Built-in plugins: each its own shared module, built only against taws::sdk
# with taws_add_plugin(), exactly as a third party builds one.
set(TAWS_PLUGIN_BUILD_DIR ${PROJECT_BINARY_DIR}/plugins CACHE INTERNAL "Where the built-in plugins are built")
set(TAWS_PLUGIN_INSTALL_SUBDIR ${CMAKE_INSTALL_LIBDIR}/taws/plugins CACHE INTERNAL "Where they are installed")
add_subdirectory(grid_layer)
add_subdirectory(rcll_machine)
add_subdirectory(planar_arm)
add_subdirectory(ring)
add_subdirectory(zone)
# The sector template lives in taws_ring since the two were merged: a
# taws_sector.so left in the build's plugin folder by an older build would
# still be found there, so it goes.
file(REMOVE ${TAWS_PLUGIN_BUILD_DIR}/taws_sector.so)
