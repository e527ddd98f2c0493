#pragma once
// How a long kernel learns that its caller wants it to stop: a plain function
// pointer and context (the engine binds its stop token), asked between rounds
// of work. An empty check never stops.

namespace taws::kernels {

struct StopCheck {
  bool (*fn)(const void* context) = nullptr;
  const void* context = nullptr;
  bool operator()() const { return fn && fn(context); }
};

}  // namespace taws::kernels
