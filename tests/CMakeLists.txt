find_package(GTest REQUIRED)
include(GoogleTest)

# Shared fixtures: temporary directories, hand-made maps, the dataset location.
add_library(taws_test_support STATIC support/TestSupport.cpp)
target_include_directories(taws_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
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

taws_add_test(test_map map/OccupancyGridTest.cpp map/MapIOTest.cpp map/InflationTest.cpp map/MapGeneratorTest.cpp)
taws_add_test(test_collision collision/GridCollisionTest.cpp collision/MeshCollisionTest.cpp)
taws_add_test(test_roadmap roadmap/RoadmapBuilderTest.cpp roadmap/RoadmapIOTest.cpp roadmap/NearestNeighborsTest.cpp)
taws_add_test(test_paths paths/TravelCostsTest.cpp)
taws_add_test(test_kernels kernels/MinPlusTest.cpp)
taws_add_test(test_sampling sampling/WaypointSamplerTest.cpp anytime/AnytimeLoopTest.cpp)
add_dependencies(test_sampling taws_ring taws_zone)
taws_add_test(test_scenario scenario/ScenarioTest.cpp pddl/PddlProblemTest.cpp)
taws_add_test(test_plugins plugins/ExtraPluginsTest.cpp plugins/BuiltinPluginsTest.cpp)
add_dependencies(test_plugins taws_grid_layer taws_rcll_machine taws_planar_arm taws_ring taws_sector taws_zone)
taws_add_test(test_cli cli/RoadmapCliTest.cpp cli/PlanCliTest.cpp)
add_dependencies(test_cli taws taws_ring taws_zone taws_rcll_machine)
taws_add_test(test_planner planners/EmbeddedPlannerTest.cpp task/PlanValidatorTest.cpp)
