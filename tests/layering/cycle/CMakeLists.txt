# A deliberately bad layering: room `low` declares that it uses `high`, which
# is declared after it (a cycle, or an upward dependency). Configuring must fail.
cmake_minimum_required(VERSION 3.25)
project(taws_layering_fixture LANGUAGES CXX)
include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${TAWS_SOURCE_DIR}/cmake)
include(TawsRooms)
set(TAWS_ROOM_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(TAWS_ROOM_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/include)
taws_add_room(low SOURCES Low.cpp USES high)
taws_add_room(high SOURCES High.cpp USES low)
