# ctest script (cmake -P): what a third-party plugin author does, end to end.
#   1. install the built project into a fresh prefix;
#   2. check that the prefix holds everything a plugin author needs;
#   3. configure and build sdk/examples/quiet_zone out of tree against it
#      (find_package(taws) + taws_add_plugin(), nothing else of taws);
#   4. load the result with the installed `taws plugins describe` and list it
#      with `taws plugins --path`, which must also find the installed built-in
#      plugins of the moved prefix.
# Arguments (-D): BUILD_DIR EXAMPLE_DIR WORK_DIR LIBDIR BINDIR INCLUDEDIR
# GENERATOR C_COMPILER, and NM (optional: checks the exported symbols).
cmake_minimum_required(VERSION 3.25)

include(${CMAKE_CURRENT_LIST_DIR}/../support/ScriptSteps.cmake)
taws_script_require(OutOfTreeExample.cmake BUILD_DIR EXAMPLE_DIR WORK_DIR LIBDIR BINDIR INCLUDEDIR GENERATOR C_COMPILER)

set(prefix ${WORK_DIR}/prefix)
set(example_build ${WORK_DIR}/build)
taws_script_work_dir(${WORK_DIR})

string(TIMESTAMP started "%s")

# 1. Install. cmake --install needs every installed target built.
if(NOT EXISTS ${BUILD_DIR}/engine/taws)
  message(FATAL_ERROR "${BUILD_DIR}/engine/taws is not built: build the default target before this test")
endif()
step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# 2. What a plugin author needs from the prefix.
set(config_dir ${prefix}/${LIBDIR}/cmake/taws)
foreach(file
    ${INCLUDEDIR}/taws/plugin.h
    ${INCLUDEDIR}/taws/plugin.hpp
    ${LIBDIR}/cmake/taws/tawsConfig.cmake
    ${LIBDIR}/cmake/taws/tawsConfigVersion.cmake
    ${LIBDIR}/cmake/taws/tawsSdkTargets.cmake
    ${LIBDIR}/cmake/taws/TawsPlugin.cmake
    ${LIBDIR}/cmake/taws/taws-plugin-exports.map
    ${BINDIR}/taws
    ${LIBDIR}/taws/plugins/taws_zone.so)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the install lacks ${file} (under ${prefix})")
  endif()
endforeach()

# 3. Build the example out of tree against the prefix alone: no package
# registry, no build tree.
step("configuring the example"
  ${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${example_build} -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_C_COMPILER=${C_COMPILER}
    -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
file(STRINGS ${example_build}/CMakeCache.txt taws_dir_line REGEX "^taws_DIR:")
if(NOT taws_dir_line STREQUAL "taws_DIR:PATH=${config_dir}")
  message(FATAL_ERROR "the example found taws elsewhere: ${taws_dir_line} (expected ${config_dir})")
endif()
step("building the example" ${CMAKE_COMMAND} --build ${example_build})
set(plugin ${example_build}/quiet_zone.so)
if(NOT EXISTS ${plugin})
  message(FATAL_ERROR "the example build made no ${plugin}")
endif()

# The installed TawsPlugin.cmake links a plain C project's plugin as it links
# the built-in ones: --no-undefined and the export map.
if(GENERATOR STREQUAL "Ninja")
  file(READ ${example_build}/build.ninja ninja_rules)
  expect_in("${ninja_rules}" "--no-undefined" "the example's link command")
  expect_in("${ninja_rules}" "--version-script=${config_dir}/taws-plugin-exports.map" "the example's link command")
endif()
# The module exports taws_plugin_entry and nothing else.
if(NM)
  step("nm" ${NM} -D --defined-only ${plugin})
  string(REGEX MATCHALL "[^\n]+" symbols "${step_output}")
  foreach(line IN LISTS symbols)
    if(NOT line MATCHES " taws_plugin_entry$" AND NOT line MATCHES " A ")
      message(FATAL_ERROR "the example exports more than taws_plugin_entry:\n${step_output}")
    endif()
  endforeach()
  expect_in("${step_output}" "taws_plugin_entry" "exported symbols")
endif()

# 4. Load it with the installed program.
set(taws ${prefix}/${BINDIR}/taws)
step("taws plugins describe" ${taws} plugins describe ${plugin})
expect_in("${step_output}" "example-quiet-zone 1.0.0" "taws plugins describe")
expect_in("${step_output}" "preference 'quiet_zone'" "taws plugins describe")
expect_in("${step_output}" "zones (records, required" "taws plugins describe")
expect_in("${step_output}" "epsilon (real, default 0.2, range [0, 1])" "taws plugins describe")

step("taws plugins describe --json" ${taws} plugins describe ${plugin} --json)
string(JSON kind GET "${step_output}" templates 0 kind)
string(JSON name GET "${step_output}" templates 0 name)
if(NOT kind STREQUAL "preference" OR NOT name STREQUAL "quiet_zone")
  message(FATAL_ERROR "taws plugins describe --json: expected preference quiet_zone, got ${kind} ${name}")
endif()

# The listing: the example first (--path), then the installed built-in
# folder of the moved prefix; nothing fails to load.
step("taws plugins --path" ${CMAKE_COMMAND} -E env --unset=TAWS_PLUGIN_PATH
  ${taws} plugins --path ${example_build} --json)
string(JSON libraries LENGTH "${step_output}" libraries)
string(JSON failures LENGTH "${step_output}" failures)
string(JSON first GET "${step_output}" libraries 0 name)
string(JSON builtin GET "${step_output}" search_path 1 path)
string(JSON builtin_source GET "${step_output}" search_path 1 source)
file(REAL_PATH ${prefix}/${LIBDIR}/taws/plugins installed_plugins)
if(NOT first STREQUAL "example-quiet-zone" OR NOT failures EQUAL 0 OR libraries LESS 2)
  message(FATAL_ERROR "taws plugins --path: expected the example first and no failures:\n${step_output}")
endif()
if(NOT builtin STREQUAL installed_plugins OR NOT builtin_source STREQUAL "built-in")
  message(FATAL_ERROR "taws plugins: the built-in folder is ${builtin} (${builtin_source}), expected ${installed_plugins}")
endif()

string(TIMESTAMP finished "%s")
math(EXPR seconds "${finished} - ${started}")
message(STATUS "out-of-tree example: installed, built and loaded in ${seconds} s")
file(REMOVE_RECURSE ${WORK_DIR})
