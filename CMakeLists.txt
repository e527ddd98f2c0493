cmake_minimum_required(VERSION 3.25)
project(taws VERSION 0.1.0 DESCRIPTION "Task-aware waypoint sampling for robot planning" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Engine and plugins export only what they declare.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(FeatureSummary)
include(CTest)

option(TAWS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TAWS_BUILD_PERF "Build the benchmarks in perf/" ON)
option(TAWS_WERROR "Treat compiler warnings as errors" OFF)
set(TAWS_SANITIZE "" CACHE STRING "Sanitizer build: '', 'address' (ASan+UBSan) or 'thread' (TSan)")
option(TAWS_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; see fuzz/run.sh)" OFF)
add_feature_info(tests TAWS_BUILD_TESTS "GoogleTest suite run by ctest")
add_feature_info(perf TAWS_BUILD_PERF "Google Benchmark suite and the ratio runner")

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(TawsCompilerFlags)

# The CUDA back end (kernels/cuda): on by default when nvcc is found.
include(CheckLanguage)
check_language(CUDA)
set(_taws_cuda_default OFF)
if(CMAKE_CUDA_COMPILER)
  set(_taws_cuda_default ON)
endif()
option(TAWS_CUDA "Build the CUDA back end (auto when nvcc is found)" ${_taws_cuda_default})
add_feature_info(cuda TAWS_CUDA "GPU kernels for all-pairs costs, segment checks and scoring (--device)")
if(TAWS_CUDA)
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 80-real 90-real 90-virtual)
  endif()
  enable_language(CUDA)
  find_package(CUDAToolkit REQUIRED)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(embree 3.13 REQUIRED)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nanoflann REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
set_package_properties(embree PROPERTIES TYPE REQUIRED PURPOSE "ray-cast collision checks")
set_package_properties(TBB PROPERTIES TYPE REQUIRED PURPOSE "parallel loops")

# The version macros (taws/version.h) every room and face can include.
configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/include/taws/version.h @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/taws/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/taws)

# Where tests and benchmarks look for the reference dataset; they skip when it is absent.
set(TAWS_DATASET_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Reference dataset (robis/, planner-outputs/)")

add_subdirectory(sdk)
add_subdirectory(kernels)
add_subdirectory(engine)
add_subdirectory(plugins)
if(TAWS_BUILD_TESTS AND BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(TAWS_BUILD_PERF)
  add_subdirectory(perf)
endif()
if(TAWS_FUZZ)
  add_subdirectory(fuzz)
endif()

# Package config: find_package(taws) gives taws::engine (every room, taws::<room>
# each), taws::ompl where it was built, taws::sdk for plugin authors, and
# taws_add_plugin(). Versioned SameMajorVersion.
include(CMakePackageConfigHelpers)
# Relative to the install prefix, so that an installed tree can be moved.
set(TAWS_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/taws/plugins)
set(TAWS_EXECUTABLE ${CMAKE_INSTALL_BINDIR}/taws)
configure_package_config_file(cmake/tawsConfig.cmake.in ${PROJECT_BINARY_DIR}/tawsConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/taws
  PATH_VARS TAWS_PLUGIN_INSTALL_DIR TAWS_EXECUTABLE)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tawsConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tawsConfig.cmake ${PROJECT_BINARY_DIR}/tawsConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/taws)
# Three export sets: a plugin author's C project loads the SDK alone, without
# the engine's dependencies (Boost, CUDA, ...).
install(EXPORT tawsSdkTargets NAMESPACE taws:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/taws)
install(EXPORT tawsEngineTargets NAMESPACE taws:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/taws)
if(TAWS_HAVE_OMPL_BRIDGE)
  install(EXPORT tawsOmplTargets NAMESPACE taws:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/taws)
endif()

# pkg-config (taws.pc): the rooms' static libraries, top room first, for build
# systems other than CMake.
get_property(_taws_rooms GLOBAL PROPERTY TAWS_ROOM_LIBRARIES)
list(REMOVE_ITEM _taws_rooms taws_ompl)
list(REVERSE _taws_rooms)
list(APPEND _taws_rooms taws_kernels)
if(TAWS_CUDA)
  list(APPEND _taws_rooms taws_kernels_cuda)
endif()
list(TRANSFORM _taws_rooms REPLACE "^taws_(.*)$" "-ltaws_\\1")
list(JOIN _taws_rooms " " TAWS_PC_LIBS)
set(TAWS_PC_PRIVATE "-lembree3 -ltbbmalloc -l${CMAKE_DL_LIBS} -lpthread")
if(TAWS_CUDA)
  string(APPEND TAWS_PC_PRIVATE " -L${CUDAToolkit_LIBRARY_DIR} -lcudart_static -lrt")
endif()
file(RELATIVE_PATH TAWS_PC_PREFIX_FROM_PCDIR ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(cmake/taws.pc.in ${PROJECT_BINARY_DIR}/taws.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/taws.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

feature_summary(WHAT ENABLED_FEATURES DISABLED_FEATURES PACKAGES_FOUND)
