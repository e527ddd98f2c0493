#pragma once
// Small helpers shared by the CUDA units: error text, owned device arrays and
// call timing. Every failure becomes "what: CUDA's message" in *error.
#include <cuda_runtime.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>

#include "taws/kernels/Device.h"

namespace taws::kernels::cuda {

// False (with *error set) when `status` is not success; clears CUDA's sticky last error.
inline bool ok(cudaError_t status, const char* what, std::string* error) {
  if (status == cudaSuccess) return true;
  if (error) *error = std::string(what) + ": " + cudaGetErrorString(status);
  cudaGetLastError();
  return false;
}

// The launch that just happened, and everything before it on the stream.
inline bool launched(const char* kernel, std::string* error) {
  return ok(cudaGetLastError(), kernel, error);
}

// Every entry point starts here: a device must be present.
inline bool device_ready(std::string* error) {
  if (cuda_device_count() > 0) return true;
  if (error) *error = "no CUDA device: " + cuda_device_description();
  return false;
}

// Device memory for `count` elements of T, freed with the object. Grows only.
template <class T>
class DeviceArray {
 public:
  DeviceArray() = default;
  ~DeviceArray() {
    if (data_) cudaFree(data_);
  }
  DeviceArray(const DeviceArray&) = delete;
  DeviceArray& operator=(const DeviceArray&) = delete;

  bool reserve(std::size_t count, std::string* error) {
    if (count <= capacity_) return true;
    if (data_) cudaFree(data_);
    data_ = nullptr;
    capacity_ = 0;
    if (!ok(cudaMalloc(reinterpret_cast<void**>(&data_), (count ? count : 1) * sizeof(T)), "cudaMalloc", error)) {
      return false;
    }
    capacity_ = count;
    return true;
  }
  bool upload(const T* host, std::size_t count, std::string* error) {
    return reserve(count, error) &&
           ok(cudaMemcpy(data_, host, count * sizeof(T), cudaMemcpyHostToDevice), "cudaMemcpy to device", error);
  }
  bool download(T* host, std::size_t count, std::string* error) const {
    return ok(cudaMemcpy(host, data_, count * sizeof(T), cudaMemcpyDeviceToHost), "cudaMemcpy to host", error);
  }
  T* get() const { return data_; }

 private:
  T* data_ = nullptr;
  std::size_t capacity_ = 0;
};

// Times the kernels of a call with events and the whole call by the host clock.
class CallTimer {
 public:
  explicit CallTimer(CudaTiming* timing) : timing_(timing), start_(std::chrono::steady_clock::now()) {
    if (timing_) {
      cudaEventCreate(&begin_);
      cudaEventCreate(&end_);
    }
  }
  ~CallTimer() {
    if (timing_) {
      cudaEventDestroy(begin_);
      cudaEventDestroy(end_);
    }
  }
  CallTimer(const CallTimer&) = delete;
  CallTimer& operator=(const CallTimer&) = delete;

  void kernels_begin() {
    if (timing_) cudaEventRecord(begin_);
  }
  void kernels_end() {
    if (timing_) cudaEventRecord(end_);
  }
  // Call after the results are on the host.
  void finish() {
    if (!timing_) return;
    float ms = 0.0f;
    if (cudaEventSynchronize(end_) == cudaSuccess && cudaEventElapsedTime(&ms, begin_, end_) == cudaSuccess) {
      timing_->kernel_ms = ms;
    }
    cudaGetLastError();
    timing_->total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  CudaTiming* timing_;
  std::chrono::steady_clock::time_point start_;
  cudaEvent_t begin_{}, end_{};
};

inline unsigned blocks_for(std::size_t items, unsigned threads) {
  return static_cast<unsigned>((items + threads - 1) / threads);
}

}  // namespace taws::kernels::cuda

namespace taws::kernels {

// The resident mask, and scratch space that batches reuse (one batch at a time).
struct CudaGrid::Impl {
  cuda::DeviceArray<std::uint8_t> mask;
  std::mutex mutex;
  cuda::DeviceArray<double> segments;
  cuda::DeviceArray<std::uint8_t> out;
};

}  // namespace taws::kernels
