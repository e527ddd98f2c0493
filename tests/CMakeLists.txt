find_package(GTest REQUIRED)
include(GoogleTest)

# Shared fixtures: temporary directories, hand-made maps, the dataset location.
add_library(taws_test_support STATIC support/TestSupport.cpp support/ChildProcess.cpp)
# Tests may include private headers of the rooms (engine/<room>/X.h) too.
target_include_directories(taws_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(taws_test_support PUBLIC taws::engine GTest::gtest nlohmann_json::nlohmann_json taws_warnings)
target_compile_definitions(taws_test_support PUBLIC
  TAWS_DATASET_DIR="${TAWS_DATASET_DIR}"
  TAWS_BINARY_DIR="${PROJECT_BINARY_DIR}"
  TAWS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One test program per room of the engine.
function(taws_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE taws_test_support GTest::gtest_main taws_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

taws_add_test(test_core core/MemoryBudgetTest.cpp core/LargeArrayTest.cpp core/StopTokenTest.cpp core/ValueTest.cpp
  core/FilesTest.cpp)
taws_add_test(test_map map/OccupancyGridTest.cpp map/MapIOTest.cpp map/InflationTest.cpp map/MapGeneratorTest.cpp)
taws_add_test(test_collision collision/GridCollisionTest.cpp collision/MeshCollisionTest.cpp)
taws_add_test(test_roadmap roadmap/RoadmapBuilderTest.cpp roadmap/RoadmapIOTest.cpp roadmap/NearestNeighborsTest.cpp)
taws_add_test(test_paths paths/TravelCostsTest.cpp)
taws_add_test(test_kernels kernels/MinPlusTest.cpp kernels/DeviceTwinTest.cpp)
add_dependencies(test_kernels taws taws_ring taws_zone)
if(TAWS_CUDA)
  # GPU kernels against their CPU twins; every test skips without a GPU.
  taws_add_test(test_cuda kernels/CudaTest.cpp)
  add_dependencies(test_cuda taws_ring taws_zone)
endif()
taws_add_test(test_sampling sampling/WaypointSamplerTest.cpp anytime/AnytimeLoopTest.cpp)
add_dependencies(test_sampling taws_ring taws_zone)
taws_add_test(test_scenario scenario/ScenarioTest.cpp pddl/PddlProblemTest.cpp)
taws_add_test(test_pipeline pipeline/PipelineTest.cpp)
add_dependencies(test_pipeline taws_ring taws_zone)
taws_add_test(test_plugins plugins/ExtraPluginsTest.cpp plugins/BuiltinPluginsTest.cpp)
add_dependencies(test_plugins taws_grid_layer taws_rcll_machine taws_planar_arm taws_ring taws_zone)
taws_add_test(test_cli cli/RoadmapCliTest.cpp cli/PlanCliTest.cpp cli/InterruptTest.cpp cli/DeterminismTest.cpp
  cli/LimitsTest.cpp cli/HostileFilesTest.cpp)
add_dependencies(test_cli taws taws_ring taws_zone taws_rcll_machine)
taws_add_test(test_planner planners/EmbeddedPlannerTest.cpp task/PlanValidatorTest.cpp)
taws_add_test(test_pddl pddl/PddlExportTest.cpp pddl/PlanParserTest.cpp pddl/WaypointFileTest.cpp pddl/PddlCliTest.cpp planners/ExternalPlannerTest.cpp)
add_dependencies(test_pddl taws taws_ring)
# A separate PDDL planner process (the embedded planner behind POPF's output form)
# for driving the external-planner runner through the anytime loop.
add_executable(taws_test_pddl_planner planners/PddlTestPlanner.cpp)
target_link_libraries(taws_test_pddl_planner PRIVATE taws::engine taws_warnings)
add_dependencies(test_pddl taws_test_pddl_planner)
target_compile_definitions(test_pddl PRIVATE
  TAWS_TEST_PDDL_PLANNER="$<TARGET_FILE:taws_test_pddl_planner>")
taws_add_test(test_bench bench/BaselinesTest.cpp bench/BenchTest.cpp bench/BenchInterruptTest.cpp bench/TinyDataset.cpp)
add_dependencies(test_bench taws taws_ring taws_zone taws_test_pddl_planner)
target_compile_definitions(test_bench PRIVATE TAWS_TEST_PDDL_PLANNER="$<TARGET_FILE:taws_test_pddl_planner>")
# The fuzz targets' seeds and past findings, replayed through the fuzzers' own
# code (fuzz/fuzz_<reader>.cpp with its entry point renamed) in every build.
set(_fuzz_replay_sources "")
foreach(reader IN ITEMS map scenario robis pddl_problem pddl_domain plan roadmap waypoints mesh)
  set(_src ${PROJECT_SOURCE_DIR}/fuzz/fuzz_${reader}.cpp)
  set_source_files_properties(${_src} PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=taws_fuzz_${reader})
  list(APPEND _fuzz_replay_sources ${_src})
endforeach()
taws_add_test(test_fuzz_replay fuzz/FuzzReplayTest.cpp ${_fuzz_replay_sources})
target_include_directories(test_fuzz_replay PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_fuzz_replay PRIVATE TAWS_FUZZ_DIR="${PROJECT_SOURCE_DIR}/fuzz")
if(TARGET taws_ompl)
  taws_add_test(test_ompl ompl/OmplBridgeTest.cpp)
  target_link_libraries(test_ompl PRIVATE taws::ompl)
endif()

# Plugin SDK: the loader's failure paths (misbehaving modules in plugins/bad/),
# the conformance suite every plugin passes, and the `taws plugins` verb.
add_subdirectory(plugins/bad)
# Host-evaluated score primitives: a plugin that only declares them, and
# plugins built against the frozen version-1 header.
add_subdirectory(plugins/shapes)
add_subdirectory(plugins/abi_v1)
# What an outside plugin author writes (libm, the kept host handle, a name clash).
add_subdirectory(plugins/authors)
# The SDK example, also built in-tree so that the conformance suite covers it
# (into tests/, not the built-in plugin folder).
taws_add_plugin(taws_example_quiet_zone
  SOURCES ${PROJECT_SOURCE_DIR}/sdk/examples/quiet_zone/quiet_zone.c
  OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins/example)
target_link_libraries(taws_example_quiet_zone PRIVATE taws_warnings)
target_sources(test_plugins PRIVATE plugins/LoaderTest.cpp plugins/ConformanceTest.cpp plugins/PluginsCommandTest.cpp
  plugins/WatchdogTest.cpp plugins/PrimitivesTest.cpp plugins/AuthorsTest.cpp)
target_compile_definitions(test_plugins PRIVATE
  TAWS_BAD_PLUGIN_DIR="${TAWS_BAD_PLUGIN_DIR}"
  TAWS_SLEEPY_PLUGIN_DIR="${TAWS_SLEEPY_PLUGIN_DIR}"
  TAWS_EXAMPLE_PLUGIN="$<TARGET_FILE:taws_example_quiet_zone>"
  TAWS_SHAPES_PLUGIN="$<TARGET_FILE:taws_test_shapes>"
  TAWS_ABI_V1_PLUGIN_DIR="${TAWS_ABI_V1_PLUGIN_DIR}"
  TAWS_AUTHORS_PLUGIN_DIR="${TAWS_AUTHORS_PLUGIN_DIR}")
add_dependencies(test_plugins taws taws_example_quiet_zone taws_test_shapes taws_test_authors ${TAWS_BAD_PLUGIN_TARGETS}
  ${TAWS_ABI_V1_PLUGIN_TARGETS})

# The out-of-tree example against an installed taws: install into a fresh
# prefix, configure and build sdk/examples/quiet_zone there with
# find_package(taws), load the result with the installed `taws plugins`.
# Needs the installed targets built (the default `all` target).
add_test(NAME sdk_example_out_of_tree
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/sdk/examples/quiet_zone
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/sdk_example
    -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
    -DBINDIR=${CMAKE_INSTALL_BINDIR}
    -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DC_COMPILER=${CMAKE_C_COMPILER}
    -DNM=${CMAKE_NM}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk/OutOfTreeExample.cmake)
set_tests_properties(sdk_example_out_of_tree PROPERTIES LABELS sdk TIMEOUT 300)

# Recorded results (tests/golden/data): roadmaps, plans, exports and bench
# outcomes byte for byte. Release builds only; not part of the sanitizer runs.
taws_add_test(test_golden golden/GoldenTest.cpp bench/TinyDataset.cpp)
add_dependencies(test_golden taws taws_ring taws_zone taws_rcll_machine)

# The layering of the rooms (cmake/TawsRooms.cmake): the tree as it is now has
# no upward include and no cycle, and the check does refuse both (fixtures in
# tests/layering that must not configure), while a clean fixture configures.
add_test(NAME layering_tree
  COMMAND ${CMAKE_COMMAND} -DMANIFEST=${PROJECT_BINARY_DIR}/rooms.txt -DSOURCE_ROOT=${PROJECT_SOURCE_DIR}/engine
    -DINCLUDE_ROOT=${PROJECT_SOURCE_DIR}/include -DDISPLAY_ROOT=${PROJECT_SOURCE_DIR}
    -P ${PROJECT_SOURCE_DIR}/cmake/TawsCheckLayering.cmake)
set_tests_properties(layering_tree PROPERTIES LABELS layering PASS_REGULAR_EXPRESSION "every include within the rooms")
add_test(NAME layering_script_refuses_an_upward_include
  COMMAND ${CMAKE_COMMAND} -DMANIFEST=${CMAKE_CURRENT_SOURCE_DIR}/layering/upward/rooms.txt
    -DSOURCE_ROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering/upward/src
    -DINCLUDE_ROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering/upward/include
    -DDISPLAY_ROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering/upward -P ${PROJECT_SOURCE_DIR}/cmake/TawsCheckLayering.cmake)
set_tests_properties(layering_script_refuses_an_upward_include PROPERTIES LABELS layering WILL_FAIL ON)
foreach(fixture IN ITEMS upward cycle clean)
  add_test(NAME layering_fixture_${fixture}
    COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/layering/${fixture}
      -B ${CMAKE_CURRENT_BINARY_DIR}/layering-${fixture} -G ${CMAKE_GENERATOR}
      -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DTAWS_SOURCE_DIR=${PROJECT_SOURCE_DIR})
  set_tests_properties(layering_fixture_${fixture} PROPERTIES LABELS layering)
endforeach()
# CMake wraps long configure errors: the patterns allow a line break between words.
set_tests_properties(layering_fixture_upward PROPERTIES
  PASS_REGULAR_EXPRESSION "room 'low'[ \n]+includes[ \n]+taws/high/High.h")
set_tests_properties(layering_fixture_cycle PROPERTIES
  PASS_REGULAR_EXPRESSION "room 'low' uses[ \n]+'high',[ \n]+which[ \n]+is[ \n]+not[ \n]+declared[ \n]+before[ \n]+it")

# The C++ API against an installed prefix: examples/cpp built out of tree
# with find_package(taws) and run (tests/cpp/CppExamples.cmake).
find_program(TAWS_PKG_CONFIG pkg-config)
add_test(NAME cpp_examples_out_of_tree
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DEXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples/cpp
    -DFACTORY_DIR=${PROJECT_SOURCE_DIR}/examples/factory
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cpp_examples
    -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
    -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DPKG_CONFIG=${TAWS_PKG_CONFIG}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cpp/CppExamples.cmake)
set_tests_properties(cpp_examples_out_of_tree PROPERTIES LABELS sdk TIMEOUT 900)
