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

# Package config for plugin authors: find_package(taws) gives taws::sdk.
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
install(EXPORT tawsTargets NAMESPACE taws:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/taws)

feature_summary(WHAT ENABLED_FEATURES DISABLED_FEATURES PACKAGES_FOUND)
