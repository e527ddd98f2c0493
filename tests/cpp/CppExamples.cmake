# ctest script (cmake -P): what a C++ user of the engine does, end to end.
#   1. install the built project into a fresh prefix (headers, static
#      libraries, the CMake package and pkg-config files, plugins);
#   2. configure and build examples/cpp out of tree against it with
#      find_package(taws) and taws::engine, nothing else of taws;
#   3. run plan_factory (plans the factory delivery from typed options, no
#      scenario file) and reuse_roadmap (one roadmap and its costs for four
#      tasks), with the installed plugin folder on TAWS_PLUGIN_PATH;
#   4. compile one file against the installed headers with pkg-config's flags.
# Arguments (-D): BUILD_DIR EXAMPLES_DIR FACTORY_DIR WORK_DIR LIBDIR INCLUDEDIR
# GENERATOR CXX_COMPILER, and PKG_CONFIG (optional).
cmake_minimum_required(VERSION 3.25)

include(${CMAKE_CURRENT_LIST_DIR}/../support/ScriptSteps.cmake)
taws_script_require(CppExamples.cmake BUILD_DIR EXAMPLES_DIR FACTORY_DIR WORK_DIR LIBDIR INCLUDEDIR GENERATOR CXX_COMPILER)

set(prefix ${WORK_DIR}/prefix)
set(example_build ${WORK_DIR}/build)
taws_script_work_dir(${WORK_DIR})

# 1. Install.
step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file
    ${INCLUDEDIR}/taws/taws.hpp
    ${INCLUDEDIR}/taws/version.h
    ${INCLUDEDIR}/taws/pipeline/Workspace.h
    ${INCLUDEDIR}/taws/kernels/Device.h
    ${INCLUDEDIR}/taws/plugin.h
    ${LIBDIR}/libtaws_core.a
    ${LIBDIR}/libtaws_pipeline.a
    ${LIBDIR}/cmake/taws/tawsEngineTargets.cmake
    ${LIBDIR}/pkgconfig/taws.pc)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the install lacks ${file} (under ${prefix})")
  endif()
endforeach()
# No private header of a room is installed.
if(EXISTS ${prefix}/${INCLUDEDIR}/taws/planners/VisitSearch.h OR EXISTS ${prefix}/${INCLUDEDIR}/core/Scratch.h)
  message(FATAL_ERROR "the install holds private headers")
endif()

# 2. Build the examples against the prefix alone.
step("configuring the examples"
  ${CMAKE_COMMAND} -S ${EXAMPLES_DIR} -B ${example_build} -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
file(STRINGS ${example_build}/CMakeCache.txt taws_dir_line REGEX "^taws_DIR:")
if(NOT taws_dir_line STREQUAL "taws_DIR:PATH=${prefix}/${LIBDIR}/cmake/taws")
  message(FATAL_ERROR "the examples found taws elsewhere: ${taws_dir_line}")
endif()
step("building the examples" ${CMAKE_COMMAND} --build ${example_build} --parallel 2)

# 3. Run them with the installed plugins.
set(env ${CMAKE_COMMAND} -E env TAWS_PLUGIN_PATH=${prefix}/${LIBDIR}/taws/plugins)
step("plan_factory" ${env} ${example_build}/plan_factory ${FACTORY_DIR})
expect_in("${step_output}" "(use_machine kenny " "plan_factory's plan")
expect_in("${step_output}" "C-DS.input delivery)" "plan_factory's plan")
step("reuse_roadmap" ${env} ${example_build}/reuse_roadmap ${FACTORY_DIR})
# The first task builds the roadmap and its costs; the three others reuse them.
string(REGEX MATCHALL "and its costs built" built "${step_output}")
string(REGEX MATCHALL "and its costs reused" reused "${step_output}")
list(LENGTH built nbuilt)
list(LENGTH reused nreused)
if(NOT nbuilt EQUAL 1 OR NOT nreused EQUAL 3)
  message(FATAL_ERROR "reuse_roadmap: expected one build and three reuses:\n${step_output}")
endif()

# 4. pkg-config: the flags compile a program against the installed headers.
if(PKG_CONFIG)
  step("pkg-config" ${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${prefix}/${LIBDIR}/pkgconfig
    ${PKG_CONFIG} --cflags taws)
  string(STRIP "${step_output}" cflags)
  separate_arguments(cflags UNIX_COMMAND "${cflags}")
  file(WRITE ${WORK_DIR}/version.cpp "#include <taws/version.h>\n#include <taws/taws.hpp>\nstatic_assert(TAWS_VERSION_MAJOR >= 0);\nint main() { return 0; }\n")
  step("compiling with pkg-config's flags" ${CXX_COMPILER} ${cflags} -fsyntax-only ${WORK_DIR}/version.cpp)
endif()
message(STATUS "C++ examples: installed, built out of tree and run")
file(REMOVE_RECURSE ${WORK_DIR})
