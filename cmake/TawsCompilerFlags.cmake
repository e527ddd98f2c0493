# Warnings and sanitizer flags shared by every target of the project.
add_library(taws_warnings INTERFACE)
target_compile_options(taws_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX,C>:-Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter>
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
