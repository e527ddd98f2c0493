# taws_zone: the preference template `zone`: ROB-IS preference regions and
# general discs, rings and polygons, hard or soft.
# Built only against the SDK (plugin.h and its C++ helpers plugin.hpp), as a
# third party would; the ring geometry shared with the other built-in plugins
# lives in plugins/common/ (header-only).
taws_add_plugin(taws_zone
  SOURCES
    ZonePlugin.cpp
  OUTPUT_DIRECTORY ${TAWS_PLUGIN_BUILD_DIR}
  INSTALL_DESTINATION ${TAWS_PLUGIN_INSTALL_SUBDIR})
target_include_directories(taws_zone PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # The batch loops vectorise only when sqrt need not set errno and compares
  # may be speculated; neither flag changes a value (unlike -ffast-math). No
  # contraction into fused multiply-adds, whatever the target: evaluate must
  # round as the host's evaluation of the declared primitives does.
  target_compile_options(taws_zone PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
endif()
if(TARGET taws_warnings)  # the project's warning flags when built in-tree
  target_link_libraries(taws_zone PRIVATE taws_warnings)
endif()
