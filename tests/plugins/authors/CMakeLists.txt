# What an outside plugin author writes (tests/plugins/AuthorsTest.cpp): a C
# plugin that calls the C maths library (linked by taws_add_plugin), keeps
# the host handle from create() and queries line of sight from concurrent
# evaluate calls, and offers a template name that another library on the
# search path offers too. A folder of its own, so that a search of the
# folders of the other test plugins never finds it.
set(TAWS_AUTHORS_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "Where the plugin-author test plugin is built")
taws_add_plugin(taws_test_authors SOURCES authors.c OUTPUT_DIRECTORY ${TAWS_AUTHORS_PLUGIN_DIR})
set_target_properties(taws_test_authors PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(taws_test_authors PRIVATE taws_warnings)
