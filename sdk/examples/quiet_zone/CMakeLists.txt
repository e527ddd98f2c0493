# An out-of-tree taws plugin: all it needs from taws is the installed SDK.
#
#   cmake -S . -B build -G Ninja -DCMAKE_PREFIX_PATH=<where taws is installed>
#   cmake --build build
#   <prefix>/bin/taws plugins describe build/quiet_zone.so
#
# `cmake --install build --prefix P` puts the plugin in P/lib/taws/plugins;
# add that folder to TAWS_PLUGIN_PATH.
cmake_minimum_required(VERSION 3.25)
project(quiet_zone VERSION 1.0.0 DESCRIPTION "Example taws plugin: soft quiet zones" LANGUAGES C)

include(GNUInstallDirs)
# taws::sdk (the headers) and taws_add_plugin(); nothing else of taws is linked.
find_package(taws 0.1 REQUIRED)

taws_add_plugin(quiet_zone
  SOURCES quiet_zone.c
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/taws/plugins)
set_target_properties(quiet_zone PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
