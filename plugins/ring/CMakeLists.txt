# taws_ring: the activity templates `ring` and `sector`, the ROB-IS doughnut (a
# ring around an item, seen along a clear line of sight) and banana (a ring
# sector centred on a direction). Both declare host-evaluated primitives.
# Built only against the SDK (plugin.h and its C++ helpers plugin.hpp), as a
# third party would; the ring geometry shared with the zone plugin lives in
# plugins/common/ (header-only).
taws_add_plugin(taws_ring
  SOURCES
    RingPlugin.cpp
  OUTPUT_DIRECTORY ${TAWS_PLUGIN_BUILD_DIR}
  INSTALL_DESTINATION ${TAWS_PLUGIN_INSTALL_SUBDIR})
target_include_directories(taws_ring PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # The batch loops vectorise only when sqrt need not set errno and compares
  # may be speculated; neither flag changes a value (unlike -ffast-math). No
  # contraction into fused multiply-adds, whatever the target: evaluate must
  # round as the host's evaluation of the declared primitives does.
  target_compile_options(taws_ring PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
endif()
if(TARGET taws_warnings)  # the project's warning flags when built in-tree
  target_link_libraries(taws_ring PRIVATE taws_warnings)
endif()
