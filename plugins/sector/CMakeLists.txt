# taws_sector: the activity template `sector`, the ROB-IS banana (a ring sector
# centred on a direction).
# Built only against the SDK (plugin.h and its C++ helpers plugin.hpp), as a
# third party would; the ring geometry shared with the other built-in plugins
# lives in plugins/common/ (header-only).
taws_add_plugin(taws_sector
  SOURCES
    SectorPlugin.cpp
  OUTPUT_DIRECTORY ${TAWS_PLUGIN_BUILD_DIR}
  INSTALL_DESTINATION ${TAWS_PLUGIN_INSTALL_SUBDIR})
target_include_directories(taws_sector PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # The batch loops vectorise only when sqrt need not set errno and compares
  # may be speculated; neither flag changes a value (unlike -ffast-math).
  target_compile_options(taws_sector PRIVATE -fno-math-errno -fno-trapping-math)
endif()
if(TARGET taws_warnings)  # the project's warning flags when built in-tree
  target_link_libraries(taws_sector PRIVATE taws_warnings)
endif()
