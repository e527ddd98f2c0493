# The plugin SDK: pure C headers, the whole contract for plugin authors, and
# the CMake helper that builds a plugin (used by the built-in plugins too).
add_library(taws_sdk INTERFACE)
add_library(taws::sdk ALIAS taws_sdk)
target_include_directories(taws_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(taws_sdk PROPERTIES EXPORT_NAME sdk)
install(TARGETS taws_sdk EXPORT tawsSdkTargets)
install(DIRECTORY include/taws DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES cmake/TawsPlugin.cmake cmake/taws-plugin-exports.map DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/taws)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/TawsPlugin.cmake)
