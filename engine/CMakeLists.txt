# The engine library: every room of the pipeline. Explicit source lists.
add_library(taws_engine STATIC
  core/AtomicFile.cpp
  core/Checksum.cpp
  core/Device.cpp
  core/Error.cpp
  core/LargeArray.cpp
  core/Log.cpp
  core/MemoryBudget.cpp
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
  planners/ExternalPlanner.cpp
  planners/Subprocess.cpp
  pddl/PddlProblem.cpp
  pddl/PddlDomain.cpp
  pddl/PddlExport.cpp
  pddl/PddlModel.cpp
  pddl/PddlWriter.cpp
  pddl/PlanParser.cpp
  pddl/Sexpr.cpp
  sampling/WaypointSampler.cpp
  scenario/ExampleScenario.cpp
  scenario/RobisConverter.cpp
  scenario/Scenario.cpp
  pipeline/Workspace.cpp
  pddl/WaypointFile.cpp
  anytime/AnytimeLoop.cpp
  anytime/Baselines.cpp
  anytime/Refinement.cpp
  plugins/PluginHost.cpp
  plugins/PluginLoader.cpp
  plugins/PluginOptions.cpp
  plugins/PluginWatchdog.cpp
  plugins/ScorePrimitives.cpp
  plugins/RoadmapScores.cpp
  report/MapDrawing.cpp
  report/PlanReport.cpp
  report/Svg.cpp
  bench/BenchReport.cpp
  bench/BenchRunner.cpp
  bench/ResultsDb.cpp
)
add_library(taws::engine ALIAS taws_engine)
set_source_files_properties(plugins/PluginLoader.cpp PROPERTIES COMPILE_DEFINITIONS
  "TAWS_BUILD_PLUGIN_DIR=\"${PROJECT_BINARY_DIR}/plugins\";TAWS_INSTALL_PLUGIN_DIR=\"${CMAKE_INSTALL_FULL_LIBDIR}/taws/plugins\"")
target_include_directories(taws_engine PUBLIC ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(taws_engine
  PUBLIC taws::kernels taws::sdk embree TBB::tbb TBB::tbbmalloc yaml-cpp nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE taws_warnings nanoflann::nanoflann ZLIB::ZLIB ${CMAKE_DL_LIBS})
# The benchmark's results database (engine/bench).
find_package(SQLite3 REQUIRED)
target_link_libraries(taws_engine PRIVATE SQLite::SQLite3)

# The OMPL bridge (taws::ompl), only where OMPL is installed.
find_package(ompl QUIET)
add_feature_info(ompl-bridge ompl_FOUND "taws::ompl: OMPL SpaceInformation as collision back end, PlannerData export")
if(ompl_FOUND)
  add_subdirectory(ompl)
endif()

# The command-line program: one file per verb.
add_executable(taws
  cli/Main.cpp
  cli/BenchCommand.cpp
  cli/ConvertCommand.cpp
  cli/ExportPddlCommand.cpp
  cli/GenerateMapCommand.cpp
  cli/PlanCommand.cpp
  cli/ReportCommand.cpp
  cli/PluginsCommand.cpp
  cli/RoadmapCommand.cpp
  cli/ValidateCommand.cpp
)
target_link_libraries(taws PRIVATE taws::engine taws_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
# The MPI mode of `taws bench`, where MPI is installed.
find_package(MPI COMPONENTS C QUIET)
add_feature_info(mpi MPI_C_FOUND "taws bench under mpirun: the ranks share one sweep")
if(MPI_C_FOUND)
  target_sources(taws PRIVATE bench/MpiSweep.cpp)
  target_compile_definitions(taws PRIVATE TAWS_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  target_link_libraries(taws PRIVATE MPI::MPI_C)
endif()
install(TARGETS taws RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
