#pragma once
// Working arrays of the builders (candidate pairs, neighbour lists, flags),
// allocated from oneTBB's scalable allocator. It keeps freed blocks of these
// sizes cached per thread, so a build that follows another reuses memory that is
// already mapped instead of page-faulting its arrays in again (with the
// process's default allocator that depends on the process's history).
#include <tbb/scalable_allocator.h>

#include <vector>

namespace taws {

template <class T>
using ScratchVector = std::vector<T, tbb::scalable_allocator<T>>;

}  // namespace taws
