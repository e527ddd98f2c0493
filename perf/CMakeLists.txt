# Benchmarks: Google Benchmark programs, each measuring the engine side by side
# with the library a user would pick instead, plus a runner that prints ratios.
find_package(benchmark REQUIRED)

find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)

function(taws_add_benchmark name)
  add_executable(${name} ${ARGN} PerfSupport.cpp)
  target_link_libraries(${name} PRIVATE taws::engine benchmark::benchmark taws_warnings)
  target_compile_definitions(${name} PRIVATE TAWS_DATASET_DIR="${TAWS_DATASET_DIR}")
endfunction()

taws_add_benchmark(bench_minplus bench_minplus.cpp)
taws_add_benchmark(bench_segments bench_segments.cpp)
taws_add_benchmark(bench_apsp bench_apsp.cpp)
taws_add_benchmark(bench_roadmap bench_roadmap.cpp)
taws_add_benchmark(bench_large bench_large.cpp)
taws_add_benchmark(bench_scoring bench_scoring.cpp)
add_dependencies(bench_scoring taws_ring taws_zone)
# OMPL's PRM is the anchor for roadmap construction.
target_include_directories(bench_roadmap SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(bench_roadmap PRIVATE ${OMPL_LIBRARIES} Boost::serialization Boost::filesystem Boost::system)

# The GPU back end against the CPU path in the same run (skips without a GPU).
if(TAWS_CUDA)
  taws_add_benchmark(bench_cuda bench_cuda.cpp)
  add_dependencies(bench_cuda taws_ring taws_zone)
endif()

# The report: every target as a ratio against its anchor from the same run.
add_executable(perf_report perf_report.cpp)
target_link_libraries(perf_report PRIVATE nlohmann_json::nlohmann_json taws_warnings)

# The paper's protocol on the reference dataset (skips with a message when absent).
add_executable(robis_protocol robis_protocol.cpp PerfSupport.cpp)
target_link_libraries(robis_protocol PRIVATE taws::engine taws_warnings)
target_compile_definitions(robis_protocol PRIVATE TAWS_DATASET_DIR="${TAWS_DATASET_DIR}")
add_dependencies(robis_protocol taws_ring taws_zone)
