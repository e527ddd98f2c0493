# A deliberately bad layering: room `low` includes a header of room `high`,
# which sits above it. Configuring this project must fail, naming the file,
# the include and what `low` may use (tests/CMakeLists.txt: layering_*).
cmake_minimum_required(VERSION 3.25)
project(taws_layering_fixture LANGUAGES CXX)
include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${TAWS_SOURCE_DIR}/cmake)
include(TawsRooms)
set(TAWS_ROOM_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(TAWS_ROOM_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/include)
taws_add_room(low SOURCES Low.cpp)
taws_add_room(high SOURCES High.cpp USES low)
