# Misbehaving plugin libraries for tests/plugins/LoaderTest.cpp, each a tiny
# module built with taws_add_plugin() like any plugin, but into the build
# tree's tests/ folder so that no search of the built-in plugin folder ever
# finds them.
set(TAWS_BAD_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "Where the misbehaving test plugins are built")

# One module per way of getting the entry point or library table wrong.
set(_bad_entry_variants
  REFUSES_HOST DECLARES_V2 INIT_FAILS INIT_FAILS_SILENTLY NO_TABLE TRUNCATED_TABLE NO_NAME
  MISSING_CALLBACK NULL_TEMPLATE COUNT_WITHOUT_LIST DUPLICATE_NAMES OPTIONS_WITHOUT_LIST
  TRUNCATED_TEMPLATE)
set(TAWS_BAD_PLUGIN_TARGETS "")
foreach(variant IN LISTS _bad_entry_variants)
  string(TOLOWER "bad_${variant}" target)
  taws_add_plugin(${target} SOURCES bad_entry.c OUTPUT_DIRECTORY ${TAWS_BAD_PLUGIN_DIR})
  target_compile_definitions(${target} PRIVATE BAD_VARIANT=BAD_${variant})
  list(APPEND TAWS_BAD_PLUGIN_TARGETS ${target})
endforeach()

taws_add_plugin(bad_no_entry SOURCES no_entry.c OUTPUT_DIRECTORY ${TAWS_BAD_PLUGIN_DIR})
taws_add_plugin(bad_throwing_entry SOURCES throwing_entry.cpp OUTPUT_DIRECTORY ${TAWS_BAD_PLUGIN_DIR})
taws_add_plugin(faulty SOURCES faulty.cpp OUTPUT_DIRECTORY ${TAWS_BAD_PLUGIN_DIR})
# Sleeps in evaluate: the watchdog of plugin calls (plugins.call_limit). A
# folder of its own, so that discovering the folder above still finds one
# loadable library.
set(TAWS_SLEEPY_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/sleepy CACHE INTERNAL "Where the sleeping test plugin is built")
taws_add_plugin(sleepy SOURCES sleepy.c OUTPUT_DIRECTORY ${TAWS_SLEEPY_PLUGIN_DIR})
list(APPEND TAWS_BAD_PLUGIN_TARGETS bad_no_entry bad_throwing_entry faulty sleepy)
foreach(target IN LISTS TAWS_BAD_PLUGIN_TARGETS)
  target_link_libraries(${target} PRIVATE taws_warnings)
endforeach()
set(TAWS_BAD_PLUGIN_TARGETS ${TAWS_BAD_PLUGIN_TARGETS} PARENT_SCOPE)
