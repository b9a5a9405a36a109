// The soak's memory sample (soak.hpp): Dear ImGui's share counted through its allocator hooks, and the
// heap in use split by glibc arena, so that a home visit that holds more says which thread holds it.
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <imgui.h>

#include "app/window/soak.hpp"

using namespace sph::app;

namespace {

/// The main arena's figure in MemorySample::arenas ("0: 30.8, 2: 0.7"), MB; -1 if it is not listed.
double mainArenaMb(const std::string& arenas) {
    if (arenas.rfind("0: ", 0) != 0) return -1.0;
    return std::atof(arenas.c_str() + 3);
}

}  // namespace

TEST(SoakMemory, CountsDearImGuisAllocationsAndGivesThemBackWithItsContext) {
    countImGuiMemory();
    const std::size_t before = imguiMemoryInUse();
    ImGui::CreateContext();
    ImGui::GetIO().Fonts->Build();  // the font atlas: a 512 x 64 texture at least, 32 kB as alpha
    const std::size_t with = imguiMemoryInUse();
    EXPECT_GT(with, before + 32 * 1024);
    EXPECT_EQ(sampleMemory().imgui, with);
    ImGui::DestroyContext();
    EXPECT_EQ(imguiMemoryInUse(), before);
}

TEST(SoakMemory, TheMainThreadsSmallBlocksShowInTheMainArena) {
    const double before = mainArenaMb(sampleMemory().arenas);
    ASSERT_GE(before, 0.0) << sampleMemory().arenas;
    // 4 MB in blocks of 64 kB: under glibc's mmap threshold, so in the main thread's arena
    std::vector<void*> blocks;
    for (int k = 0; k < 64; ++k) {
        blocks.push_back(std::malloc(64 * 1024));
        static_cast<char*>(blocks.back())[0] = 1;
    }
    const MemorySample held = sampleMemory();
    for (void* b : blocks) std::free(b);
    EXPECT_NEAR(mainArenaMb(held.arenas) - before, 4.0, 0.2) << held.arenas;
}
