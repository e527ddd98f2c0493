# libFuzzer targets, one per reader of hostile input (configure with
# -DTAWS_FUZZ=ON and clang; fuzz/run.sh does it all). The engine itself is
# compiled with -fsanitize=fuzzer-no-link (top-level CMakeLists.txt) so that
# the fuzzer sees coverage inside the readers, not just in these files.
set(TAWS_FUZZ_TARGETS map scenario robis pddl_problem pddl_domain plan roadmap waypoints mesh)
set(_fuzz_all "")
foreach(reader IN LISTS TAWS_FUZZ_TARGETS)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_include_directories(fuzz_${reader} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${reader} PRIVATE taws::engine taws_warnings)
  list(APPEND _fuzz_all fuzz_${reader})
endforeach()
# `cmake --build B --target fuzz_all` builds the fuzzers and only what they need.
add_custom_target(fuzz_all DEPENDS ${_fuzz_all})
