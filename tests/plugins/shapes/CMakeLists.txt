# A third-party-style plugin that declares its functions as host-evaluated
# primitives and has no evaluate (tests/plugins/PrimitivesTest.cpp), built
# with taws_add_plugin() like any plugin, into the build tree's tests/ folder.
taws_add_plugin(taws_test_shapes SOURCES shapes.c OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(taws_test_shapes PRIVATE taws_warnings)
