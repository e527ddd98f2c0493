# The engine library: every room of the pipeline. Explicit source lists.
add_library(taws_engine STATIC
  core/AtomicFile.cpp
  core/Checksum.cpp
  core/Error.cpp
  core/Log.cpp
  map/BoxDecomposition.cpp
  map/Inflation.cpp
  map/MapGenerator.cpp
  map/MapIO.cpp
  map/OccupancyGrid.cpp
  collision/CollisionChecker.cpp
  collision/EmbreeScene.cpp
  collision/GridCollisionChecker.cpp
  collision/GridTraversal.cpp
  collision/MeshIO.cpp
  collision/MeshCollisionChecker.cpp
  roadmap/BatchBuilder.cpp
  roadmap/ExpansionBuilder.cpp
  roadmap/NearestNeighbors.cpp
  roadmap/Roadmap.cpp
  roadmap/RoadmapIO.cpp
  roadmap/StartCheck.cpp
  paths/TravelCosts.cpp
  task/TaskModel.cpp
  task/PlanValidator.cpp
  planners/EmbeddedPlanner.cpp
  planners/Planner.cpp
  pddl/PddlProblem.cpp
  pddl/Sexpr.cpp
  sampling/WaypointSampler.cpp
  scenario/ExampleScenario.cpp
  scenario/RobisConverter.cpp
  scenario/Scenario.cpp
  scenario/Workspace.cpp
  anytime/AnytimeLoop.cpp
  plugins/PluginHost.cpp
  plugins/PluginLoader.cpp
  plugins/PluginOptions.cpp
  plugins/RoadmapScores.cpp
  report/MapDrawing.cpp
  report/PlanReport.cpp
  report/Svg.cpp
)
add_library(taws::engine ALIAS taws_engine)
set_source_files_properties(plugins/PluginLoader.cpp PROPERTIES COMPILE_DEFINITIONS
  "TAWS_BUILD_PLUGIN_DIR=\"${PROJECT_BINARY_DIR}/plugins\";TAWS_INSTALL_PLUGIN_DIR=\"${CMAKE_INSTALL_FULL_LIBDIR}/taws/plugins\"")
target_include_directories(taws_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(taws_engine
  PUBLIC taws::kernels taws::sdk embree TBB::tbb yaml-cpp nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE taws_warnings nanoflann::nanoflann ZLIB::ZLIB ${CMAKE_DL_LIBS})

# The command-line program: one file per verb.
add_executable(taws
  cli/Main.cpp
  cli/ConvertCommand.cpp
  cli/GenerateMapCommand.cpp
  cli/PlanCommand.cpp
  cli/RoadmapCommand.cpp
)
target_link_libraries(taws PRIVATE taws::engine taws_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS taws RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
