# The engine: one static library per room, declared bottom up, each linked
# only to the rooms it may use (cmake/TawsRooms.cmake checks every include
# against that at configure time). taws::engine is all of them; the
# command-line program is a thin layer on top. Explicit source lists.
include(TawsRooms)
set(TAWS_ROOM_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
set(TAWS_ROOM_INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/include)
find_package(SQLite3 REQUIRED)

# taws::kernels (kernels/) sits below every room.
taws_declare_room(kernels)

taws_add_room(core
  SOURCES AtomicFile.cpp Checksum.cpp Device.cpp Error.cpp Files.cpp LargeArray.cpp Log.cpp MemoryBudget.cpp Parse.cpp
          StopToken.cpp Value.cpp Yaml.cpp
  USES kernels
  PUBLIC taws::kernels yaml-cpp TBB::tbb TBB::tbbmalloc Threads::Threads
  PRIVATE ZLIB::ZLIB)
# The version macros (taws/version.h), generated into the build tree and installed beside the headers.
target_include_directories(taws_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)

taws_add_room(map
  SOURCES BoxDecomposition.cpp Inflation.cpp MapGenerator.cpp MapIO.cpp OccupancyGrid.cpp
  USES core)

taws_add_room(collision
  SOURCES CollisionChecker.cpp EmbreeScene.cpp GridCollisionChecker.cpp GridTraversal.cpp MeshIO.cpp
          MeshCollisionChecker.cpp
  USES core map kernels
  PUBLIC embree)

taws_add_room(roadmap
  SOURCES BatchBuilder.cpp ExpansionBuilder.cpp NearestNeighbors.cpp Roadmap.cpp RoadmapIO.cpp StartCheck.cpp
  USES core collision
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE nanoflann::nanoflann)

taws_add_room(paths
  SOURCES TravelCosts.cpp
  USES core roadmap kernels)

taws_add_room(sampling
  SOURCES WaypointSampler.cpp
  USES core roadmap)

taws_add_room(plugins
  SOURCES PluginCheck.cpp PluginHost.cpp PluginLoader.cpp PluginOptions.cpp PluginWatchdog.cpp RoadmapScores.cpp
    ScorePrimitives.cpp
  USES core map collision roadmap kernels
  PUBLIC taws::sdk
  PRIVATE ${CMAKE_DL_LIBS})
set_source_files_properties(plugins/PluginLoader.cpp PROPERTIES COMPILE_DEFINITIONS
  "TAWS_BUILD_PLUGIN_DIR=\"${PROJECT_BINARY_DIR}/plugins\";TAWS_INSTALL_PLUGIN_DIR=\"${CMAKE_INSTALL_FULL_LIBDIR}/taws/plugins\"")

taws_add_room(task
  SOURCES PlanValidator.cpp TaskModel.cpp TaskSpec.cpp
  USES core)

taws_add_room(pddl
  SOURCES PddlDomain.cpp PddlExport.cpp PddlModel.cpp PddlProblem.cpp PddlWriter.cpp PlanParser.cpp Sexpr.cpp
          WaypointFile.cpp
  USES core roadmap task
  PUBLIC nlohmann_json::nlohmann_json)

taws_add_room(planners
  SOURCES EmbeddedPlanner.cpp ExternalPlanner.cpp Planner.cpp PlannerFactory.cpp Subprocess.cpp
  USES core kernels task pddl)

taws_add_room(anytime
  SOURCES AnytimeLoop.cpp Baselines.cpp Refinement.cpp TaskSpace.cpp
  USES core collision roadmap paths sampling plugins task planners)

taws_add_room(pipeline
  SOURCES Approach.cpp Workspace.cpp
  USES core map collision roadmap paths sampling plugins task pddl planners anytime)

taws_add_room(scenario
  SOURCES ExampleScenario.cpp RobisConverter.cpp Scenario.cpp
  USES pipeline)

taws_add_room(report
  SOURCES MapDrawing.cpp PlanReport.cpp Svg.cpp
  USES pipeline)

taws_add_room(bench
  SOURCES BenchReport.cpp BenchRunner.cpp ResultsDb.cpp
  USES scenario report
  PRIVATE SQLite::SQLite3)

# Every room: what a C++ caller links (find_package(taws) gives taws::engine).
add_library(taws_engine INTERFACE)
add_library(taws::engine ALIAS taws_engine)
set_target_properties(taws_engine PROPERTIES EXPORT_NAME engine)
get_property(_taws_rooms GLOBAL PROPERTY TAWS_ROOM_LIBRARIES)
target_link_libraries(taws_engine INTERFACE ${_taws_rooms})
install(TARGETS taws_engine ${_taws_rooms} EXPORT tawsEngineTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The public headers (include/taws/<room>/); private ones stay beside their sources.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/taws DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The OMPL bridge (taws::ompl), only where OMPL is installed.
find_package(ompl QUIET)
add_feature_info(ompl-bridge ompl_FOUND "taws::ompl: OMPL SpaceInformation as collision back end, PlannerData export")
if(ompl_FOUND)
  add_subdirectory(ompl)
  set(TAWS_HAVE_OMPL_BRIDGE ON PARENT_SCOPE)
endif()

# The command-line program: one file per verb.
taws_check_room(cli USES bench)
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
  cli/Signals.cpp
)
target_include_directories(taws PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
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

# The layering as configured, for the script-mode check (tests/CMakeLists.txt).
taws_write_room_manifest(${PROJECT_BINARY_DIR}/rooms.txt)
