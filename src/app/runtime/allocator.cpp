#include "app/runtime/allocator.hpp"

#include <malloc.h>

namespace sph::app {

void configureAllocator() {
    constexpr int kThreshold = 1 << 20;
    mallopt(M_MMAP_THRESHOLD, kThreshold);
    mallopt(M_TRIM_THRESHOLD, kThreshold);
}

}  // namespace sph::app
