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

/// A home visit with `heap` MB in use, `imgui` MB of it Dear ImGui's, `own` MB of own memory.
MemorySample visit(double heap, double imgui, double own) {
    MemorySample m;
    m.heapInUse = static_cast<std::size_t>(heap * 1048576.0);
    m.imgui = static_cast<std::size_t>(imgui * 1048576.0);
    m.own = static_cast<std::size_t>(own * 1048576.0);
    return m;
}

}  // namespace

// The soak's memory criterion: Dear ImGui's draw lists keep the size of the busiest panel frame, a
// ceiling, not a leak, so its share is judged against kImGuiCeiling and the rest of the heap in use by
// its growth. Seed 3 under the tracker: ImGui's share stepped 1.35 -> 2.11 MB at visit 17 and the heap in
// use went 35.5 -> 37.3 MB, +5.2 % with ImGui's and +3.1 % without: a pass now, a failure before.
TEST(SoakMemory, DearImGuisBusiestFrameIsACeilingAndTheRestOfTheHeapIsJudgedByItsGrowth) {
    std::vector<MemorySample> visits = {visit(35.6, 1.22, 30.3), visit(35.5, 1.35, 30.5)};
    for (int k = 0; k < 14; ++k) visits.push_back(visit(36.0, 1.39, 30.7));
    for (int k = 0; k < 28; ++k) visits.push_back(visit(37.3, 2.11, 30.9));
    const SoakMemoryVerdict v = judgeSoakMemory(visits);
    EXPECT_NEAR(v.heapWithImGui, 37.3 / 35.5 - 1.0, 1e-6);
    EXPECT_NEAR(v.heap, (37.3 - 2.11) / (35.5 - 1.35) - 1.0, 1e-6);
    EXPECT_GT(v.heapWithImGui, kSoakMaxGrowth) << "the old criterion failed this run";
    EXPECT_TRUE(v.ok) << "heap less ImGui's " << v.heap << ", ImGui's " << v.imgui;
    // 2 MB held outside ImGui at one visit still fails (seed 3's visits 94-126 at 30 minutes)
    visits[20] = visit(39.4, 2.11, 31.0);
    EXPECT_FALSE(judgeSoakMemory(visits).ok);
    visits[20] = visit(37.3, 2.11, 30.9);
    // and so does ImGui's share past its ceiling, or the own memory's trend
    visits.back() = visit(37.3 + 3.0, 2.11 + 3.0, 30.9);
    EXPECT_FALSE(judgeSoakMemory(visits).ok);
    visits.back() = visit(37.3, 2.11, 30.9);
    for (std::size_t k = visits.size() / 2; k < visits.size(); ++k) visits[k].own = static_cast<std::size_t>(33.0 * 1048576.0);
    EXPECT_FALSE(judgeSoakMemory(visits).ok);
}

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
