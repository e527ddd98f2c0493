# The engine's rooms: one static library per folder of engine/, each linked
# only to the rooms it may use, declared bottom up so that the layering has
# no cycle. Every configure checks that the room's files include nothing of a
# room it may not use (an upward or undeclared edge fails the configure); the
# ctest `layering_tree` checks the tree again in script mode, so an include
# added after the last configure is caught too.
#
#   taws_declare_room(<room>)        a room built elsewhere (kernels)
#   taws_add_room(<room> SOURCES <files...> [USES <rooms...>]
#                 [PUBLIC <libs...>] [PRIVATE <libs...>])
#   taws_check_room(<room> [USES <rooms...>])   the include check alone (the command line)
#
# Where a room's files live: ${TAWS_ROOM_SOURCE_ROOT}/<room>/ (sources and
# private headers, included as "<room>/X.h") and
# ${TAWS_ROOM_INCLUDE_ROOT}/taws/<room>/ (public headers, "taws/<room>/X.h").
# The check only sees includes in quotes: system and third-party headers use <...>.

# The files of a room that the check reads.
function(_taws_room_files room out)
  file(GLOB files
    ${TAWS_ROOM_SOURCE_ROOT}/${room}/*.cpp ${TAWS_ROOM_SOURCE_ROOT}/${room}/*.h
    ${TAWS_ROOM_SOURCE_ROOT}/${room}/*.hpp ${TAWS_ROOM_INCLUDE_ROOT}/taws/${room}/*.h
    ${TAWS_ROOM_INCLUDE_ROOT}/taws/${room}/*.hpp)
  set(${out} ${files} PARENT_SCOPE)
endfunction()

# Fails with a message naming the file, the include and what the room may use
# when a file of `room` includes a room outside `allowed`. `rooms` is every
# room name the project has (an include of another folder is not a room's).
function(_taws_check_includes room allowed rooms)
  _taws_room_files(${room} files)
  foreach(file IN LISTS files)
    file(STRINGS ${file} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    foreach(line IN LISTS lines)
      if(line MATCHES "\"taws/([a-z_]+)/([^\"]+)\"")
        set(target ${CMAKE_MATCH_1})
        set(header "taws/${CMAKE_MATCH_1}/${CMAKE_MATCH_2}")
      elseif(line MATCHES "\"([a-z_]+)/([^\"]+)\"")
        set(target ${CMAKE_MATCH_1})
        set(header "${CMAKE_MATCH_1}/${CMAKE_MATCH_2}")
        # A private header of a folder that is not a room (tests' support/, kernels' cpu/): not an edge.
        if(NOT target IN_LIST rooms)
          continue()
        endif()
      else()
        continue()
      endif()
      if(NOT target IN_LIST allowed)
        list(REMOVE_ITEM allowed ${room})
        list(JOIN allowed ", " may)
        if(may STREQUAL "")
          set(may "nothing")
        endif()
        if(NOT DEFINED TAWS_ROOM_DISPLAY_ROOT)
          set(TAWS_ROOM_DISPLAY_ROOT ${CMAKE_SOURCE_DIR})
        endif()
        file(RELATIVE_PATH shown ${TAWS_ROOM_DISPLAY_ROOT} ${file})
        message(FATAL_ERROR "${shown}: room '${room}' includes ${header}, but '${room}' may use only: ${may} "
                            "(an upward edge, or a dependency missing from its taws_add_room USES)")
      endif()
    endforeach()
  endforeach()
endfunction()

# The rooms `room` may use: its USES and everything they may use.
function(_taws_allowed room uses out)
  set(allowed ${room})
  get_property(declared GLOBAL PROPERTY TAWS_ROOMS)
  foreach(u IN LISTS uses)
    if(NOT u IN_LIST declared)
      message(FATAL_ERROR "room '${room}' uses '${u}', which is not declared before it "
                          "(rooms are declared bottom up, so the layering has no cycle)")
    endif()
    get_property(below GLOBAL PROPERTY TAWS_ROOM_${u}_ALLOWED)
    list(APPEND allowed ${below})
  endforeach()
  list(REMOVE_DUPLICATES allowed)
  set(${out} ${allowed} PARENT_SCOPE)
endfunction()

function(_taws_register room allowed)
  get_property(declared GLOBAL PROPERTY TAWS_ROOMS)
  if(room IN_LIST declared)
    message(FATAL_ERROR "room '${room}' is declared twice")
  endif()
  set_property(GLOBAL APPEND PROPERTY TAWS_ROOMS ${room})
  set_property(GLOBAL PROPERTY TAWS_ROOM_${room}_ALLOWED ${allowed})
  # The manifest the script-mode check reads: one "room:allowed,..." line per room.
  list(JOIN allowed "," joined)
  set_property(GLOBAL APPEND PROPERTY TAWS_ROOM_MANIFEST "${room}:${joined}")
endfunction()

# Every folder that could hold a room (for telling rooms from other folders).
function(_taws_room_candidates out)
  file(GLOB entries LIST_DIRECTORIES true ${TAWS_ROOM_SOURCE_ROOT}/* ${TAWS_ROOM_INCLUDE_ROOT}/taws/*)
  set(names "")
  foreach(e IN LISTS entries)
    if(IS_DIRECTORY ${e})
      get_filename_component(n ${e} NAME)
      list(APPEND names ${n})
    endif()
  endforeach()
  get_property(declared GLOBAL PROPERTY TAWS_ROOMS)
  list(APPEND names ${declared})
  list(REMOVE_DUPLICATES names)
  set(${out} ${names} PARENT_SCOPE)
endfunction()

function(taws_declare_room room)
  _taws_register(${room} ${room})
endfunction()

function(taws_check_room room)
  cmake_parse_arguments(ARG "" "" "USES" ${ARGN})
  _taws_allowed(${room} "${ARG_USES}" allowed)
  _taws_room_candidates(rooms)
  _taws_check_includes(${room} "${allowed}" "${rooms}")
  _taws_register(${room} "${allowed}")
endfunction()

function(taws_add_room room)
  cmake_parse_arguments(ARG "" "" "SOURCES;USES;PUBLIC;PRIVATE" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "taws_add_room(${room}): SOURCES is required")
  endif()
  taws_check_room(${room} USES ${ARG_USES})
  list(TRANSFORM ARG_SOURCES PREPEND ${TAWS_ROOM_SOURCE_ROOT}/${room}/)
  add_library(taws_${room} STATIC ${ARG_SOURCES})
  add_library(taws::${room} ALIAS taws_${room})
  set_target_properties(taws_${room} PROPERTIES EXPORT_NAME ${room})
  target_include_directories(taws_${room}
    PUBLIC $<BUILD_INTERFACE:${TAWS_ROOM_INCLUDE_ROOT}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${TAWS_ROOM_SOURCE_ROOT})
  set(uses "")
  foreach(u IN LISTS ARG_USES)
    if(TARGET taws_${u})
      list(APPEND uses taws_${u})
    endif()
  endforeach()
  target_link_libraries(taws_${room} PUBLIC ${uses} ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  if(TARGET taws_warnings)
    target_link_libraries(taws_${room} PRIVATE $<BUILD_INTERFACE:taws_warnings>)
  endif()
  set_property(GLOBAL APPEND PROPERTY TAWS_ROOM_LIBRARIES taws_${room})
endfunction()

# Writes the manifest for the script-mode check (cmake -P TawsCheckLayering.cmake).
function(taws_write_room_manifest file)
  get_property(lines GLOBAL PROPERTY TAWS_ROOM_MANIFEST)
  list(JOIN lines "\n" text)
  file(WRITE ${file} "${text}\n")
endfunction()
