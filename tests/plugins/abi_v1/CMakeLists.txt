# Plugins built against the frozen copy of the version-1 plugin.h in this
# folder (the SDK header as it was before the host-evaluated score primitives),
# never against sdk/include: the current host must load and run them
# unchanged (tests/plugins/PrimitivesTest.cpp). Built like taws_add_plugin()
# does, without taws::sdk.
set(TAWS_ABI_V1_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "Where the plugins built against the v1 header are built")
set(TAWS_ABI_V1_PLUGIN_TARGETS "")
function(taws_add_v1_plugin target)
  add_library(${target} MODULE ${ARGN} ${CMAKE_CURRENT_SOURCE_DIR}/frozen_header_check.c)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    C_VISIBILITY_PRESET hidden
    POSITION_INDEPENDENT_CODE ON
    LIBRARY_OUTPUT_DIRECTORY ${TAWS_ABI_V1_PLUGIN_DIR})
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_link_options(${target} PRIVATE "LINKER:--version-script=${_TAWS_PLUGIN_CMAKE_DIR}/taws-plugin-exports.map")
    if(NOT TAWS_PLUGIN_ALLOW_UNDEFINED)
      target_link_options(${target} PRIVATE "LINKER:--no-undefined")
    endif()
  endif()
  target_link_libraries(${target} PRIVATE taws_warnings)
endfunction()
taws_add_v1_plugin(abi_v1_activity v1_activity.c)
taws_add_v1_plugin(abi_v1_quiet_zone ${PROJECT_SOURCE_DIR}/sdk/examples/quiet_zone/quiet_zone.c)
set(TAWS_ABI_V1_PLUGIN_TARGETS abi_v1_activity abi_v1_quiet_zone PARENT_SCOPE)
