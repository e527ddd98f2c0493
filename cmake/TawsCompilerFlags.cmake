# Warnings and sanitizer flags shared by every target of the project.
# -Wno-missing-field-initializers: the typed options are aggregates with a
# default for every member, meant to be filled by designated initializers
# naming only what differs; GCC 12 warns about the members left out anyway.
add_library(taws_warnings INTERFACE)
target_compile_options(taws_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX,C>:-Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter -Wno-missing-field-initializers>
  $<$<AND:$<COMPILE_LANGUAGE:CXX,C>,$<BOOL:${TAWS_WERROR}>>:-Werror>)

if(TAWS_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(TAWS_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT TAWS_SANITIZE STREQUAL "")
  message(FATAL_ERROR "TAWS_SANITIZE must be '', 'address' or 'thread', not '${TAWS_SANITIZE}'")
endif()

# Fuzzing (fuzz/): libFuzzer comes with clang. Every target gets coverage
# instrumentation so that the fuzzer sees the readers' branches; only the
# fuzz executables link the libFuzzer driver.
if(TAWS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TAWS_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options($<$<COMPILE_LANGUAGE:CXX,C>:-fsanitize=fuzzer-no-link>)
endif()

# Instrumented plugins call into the sanitizer runtime, which clang links into
# the executable only: taws_add_plugin() then drops --no-undefined.
if(NOT TAWS_SANITIZE STREQUAL "" OR TAWS_FUZZ)
  set(TAWS_PLUGIN_ALLOW_UNDEFINED ON)
endif()
