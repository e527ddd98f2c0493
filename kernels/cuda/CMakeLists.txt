# The CUDA back end: GPU twins of the CPU kernels (Device.h), linked into
# taws_kernels. Built for CMAKE_CUDA_ARCHITECTURES (default: sm_80 and sm_90
# code plus compute_90 PTX, which newer GPUs compile at load time).
add_library(taws_kernels_cuda STATIC
  Runtime.cu
  FloydWarshall.cu
  ShortestPaths.cu
  Segments.cu
  Scoring.cu)
target_include_directories(taws_kernels_cuda PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_CURRENT_SOURCE_DIR}/../include)
set_target_properties(taws_kernels_cuda PROPERTIES EXPORT_NAME kernels_cuda CUDA_STANDARD 17 CUDA_STANDARD_REQUIRED ON CUDA_EXTENSIONS OFF)
# --fmad=false: no fused multiply-adds, so the shared host/device rules
# (GridWalk.h, ScorePrimitives.h) round exactly as on the CPU.
target_compile_options(taws_kernels_cuda PRIVATE
  $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false --expt-relaxed-constexpr -Xcompiler=-Wall>)
# The static runtime loads the driver at run time: binaries start (and fall
# back to the CPU) on machines without one.
target_link_libraries(taws_kernels_cuda PUBLIC CUDA::cudart_static)
