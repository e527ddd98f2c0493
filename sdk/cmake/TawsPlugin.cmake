# taws_add_plugin(<target> SOURCES <files...> [OUTPUT_DIRECTORY <dir>] [INSTALL_DESTINATION <dir>])
#
# Builds a taws plugin: a shared module compiled against the SDK headers only,
# with hidden visibility so that it exports nothing but taws_plugin_entry,
# linked with the C maths library (libm) on systems that have one apart.
# The built-in plugins use this exactly as a third party does after
# find_package(taws).
set(_TAWS_PLUGIN_CMAKE_DIR "${CMAKE_CURRENT_LIST_DIR}" CACHE INTERNAL "Where TawsPlugin.cmake and its export map live")

function(taws_add_plugin target)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY;INSTALL_DESTINATION" "SOURCES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "taws_add_plugin(${target}): SOURCES is required")
  endif()
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE taws::sdk)
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    POSITION_INDEPENDENT_CODE ON)
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  endif()
  # A plugin may be plain C (a project with LANGUAGES C has no C++ compiler).
  get_property(languages GLOBAL PROPERTY ENABLED_LANGUAGES)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" OR CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    # Refuse undefined symbols at link time: a plugin calls into taws only
    # through the host API table, and may use the C and C++ runtimes and the
    # libraries it links itself (target_link_libraries). Export
    # taws_plugin_entry alone.
    set(map "${_TAWS_PLUGIN_CMAKE_DIR}/taws-plugin-exports.map")
    target_link_options(${target} PRIVATE "LINKER:--version-script=${map}")
    # Sanitizer and fuzzing builds leave their runtime's symbols to the executable.
    if(NOT TAWS_PLUGIN_ALLOW_UNDEFINED)
      target_link_options(${target} PRIVATE "LINKER:--no-undefined")
    endif()
    set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${map})
  endif()
  # The C maths library (sqrt, exp, atan2, ...): a C++ plugin gets it with
  # the C++ runtime, a C plugin would otherwise fail --no-undefined.
  if(UNIX AND NOT APPLE)
    target_link_libraries(${target} PRIVATE m)
  endif()
  if("CXX" IN_LIST languages)
    target_compile_features(${target} PRIVATE cxx_std_20)
  endif()
  if(ARG_INSTALL_DESTINATION)
    install(TARGETS ${target} LIBRARY DESTINATION ${ARG_INSTALL_DESTINATION})
  endif()
endfunction()
