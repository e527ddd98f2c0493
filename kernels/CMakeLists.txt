# Hot batch loops behind plain functions: shortest paths, min-plus kernels and
# the host-evaluated score primitives.
# One ISA per translation unit, each with its own flags, chosen at run time.
# The CUDA back end (kernels/cuda, TAWS_CUDA) implements the GPU twins
# declared in Device.h; without it a stub makes them fail cleanly.
add_library(taws_kernels STATIC
  cpu/Device.cpp
  cpu/Dijkstra.cpp
  cpu/MinPlus.cpp
  cpu/MinPlusScalar.cpp
  cpu/MinPlusAvx2.cpp
  cpu/MinPlusAvx512.cpp
  cpu/Scoring.cpp)
add_library(taws::kernels ALIAS taws_kernels)
set_target_properties(taws_kernels PROPERTIES EXPORT_NAME kernels)
target_include_directories(taws_kernels
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(taws_kernels PUBLIC TBB::tbb PRIVATE $<BUILD_INTERFACE:taws_warnings>)
install(DIRECTORY include/taws DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set_source_files_properties(cpu/MinPlusAvx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(cpu/MinPlusAvx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx512bw;-mavx512dq;-mfma")
# The score primitives' loops vectorise only when sqrt need not set errno and
# compares may be speculated (neither changes a value); no fused
# multiply-adds, so that they round as plugin.h specifies on any target.
set_source_files_properties(cpu/Scoring.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
if(TAWS_CUDA)
  add_subdirectory(cuda)
  target_link_libraries(taws_kernels PRIVATE taws_kernels_cuda)
  install(TARGETS taws_kernels_cuda EXPORT tawsEngineTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
else()
  target_sources(taws_kernels PRIVATE cpu/CudaStub.cpp)
endif()
install(TARGETS taws_kernels EXPORT tawsEngineTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
