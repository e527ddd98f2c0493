// scalar build of the min-plus kernels (compiled with this ISA's flags only).
#include <algorithm>
#include <cstddef>

#include "cpu/MinPlusImpl.h"

namespace taws::kernels::scalar {
#include "cpu/MinPlusGeneric.inl"
}  // namespace taws::kernels::scalar
