// The allocator's policy: memory the solver thread frees goes back to the system, so what the soak
// measures at home is the program's (issue 27: a freed scene's arrays stayed resident in the solver
// thread's arena, 10 MB at a home visit, with the heap in use unchanged).
#include <cstring>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "app/runtime/allocator.hpp"
#include "app/window/soak.hpp"

using namespace sph::app;

TEST(Allocator, BlocksAThreadFreesLeaveItsResidentMemory) {
    configureAllocator();
    long grown = 0;
    std::thread t([&] {
        {
            // a large block freed first: glibc's dynamic thresholds would rise to its size
            std::vector<char> big(24u << 20);
            std::memset(big.data(), 1, big.size());
        }
        const MemorySample before = sampleMemory();
        {
            // a scene's arrays: 12 blocks of 2 MB, written, then freed
            std::vector<std::vector<char>> arrays;
            for (int k = 0; k < 12; ++k) {
                arrays.emplace_back(2u << 20);
                std::memset(arrays.back().data(), 2, arrays.back().size());
            }
        }
        const MemorySample after = sampleMemory();
        grown = static_cast<long>(after.own) - static_cast<long>(before.own);
    });
    t.join();
    // 24 MB were written and freed; what stays is the allocator's bookkeeping, well under a block
    EXPECT_LT(grown, 2L << 20) << "the freed blocks stayed resident: " << grown / 1048576.0 << " MB";
}
