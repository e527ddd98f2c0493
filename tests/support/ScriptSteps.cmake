# Shared by the ctest scripts (cmake -P) that install the project and build
# against it: argument checks, a fresh work folder, and steps that fail the
# test with the command's output.
#   taws_script_require(SCRIPT VAR...)   each -DVAR=... must be given
#   taws_script_work_dir(DIR)            DIR emptied and made
#   step(WHAT COMMAND...)                runs COMMAND; its stdout lands in `step_output`
#   expect_in(TEXT FRAGMENT WHAT)        fails unless FRAGMENT is in TEXT

macro(taws_script_require script)
  foreach(var ${ARGN})
    if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
      message(FATAL_ERROR "${script}: -D${var}=... is required")
    endif()
  endforeach()
endmacro()

function(taws_script_work_dir dir)
  file(REMOVE_RECURSE ${dir})
  file(MAKE_DIRECTORY ${dir})
endfunction()

function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (exit ${rc}):\n${ARGN}\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

function(expect_in text fragment what)
  string(FIND "${text}" "${fragment}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${what}: expected '${fragment}' in:\n${text}")
  endif()
endfunction()
