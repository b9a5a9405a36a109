#pragma once
// The soak test's driver (`sphdemo --soak FRAMES [--soak-seed S]`, scripts/soak): a seeded random walk
// of what a player does in the window, one action every few drawn frames: sliders to their ends and
// back (h, B, dt and every registered effect's parameter the panel shows), kernel, method and wall
// switches, effects off and on (every listable one), resets, spacing changes,
// scene switches, recording on and off, screenshots, the mouse force, pinning a particle. It starts
// with a tour of every scene at the walk's finest spacing (so buffers that keep their largest size
// have it before the first sample); every
// kHomeEvery frames it returns home (the first scene at its own spacing and settings) and the window
// samples its resident memory there, so leaks show as growth between visits to the same state.
// The plan is pure (no window): the same seed gives the same actions at the same frames.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "sim/effects/effect.hpp"

namespace sph::app {

struct SoakAction {
    enum class Kind {
        H,          ///< h to `value` spacings
        B,          ///< WCSPH stiffness, Pa
        Param,      ///< a registered effect parameter (`index` into soakParams()) to `value`
        Dt,         ///< fixed dt, s (kept stable by the panel's rule)
        Kernel,     ///< `index`: cubic spline, Mueller, Gaussian
        Method,     ///< `index`: WCSPH, DFSPH, PBF
        Walls,      ///< `index`: clamp, wall particles
        Effect,     ///< toggle listable effect `index` (listableEffects(): gravity, pressure, viscosity, ...)
        Reset,
        Spacing,    ///< the particle set at `value` times the scene's spacing (resets)
        Scene,      ///< switch to scene `name`
        Record,     ///< V: start or stop recording
        Screenshot, ///< P
        Pause,      ///< space
        Push,       ///< the mouse force at the view's centre, `value` seconds of it
        Pin,        ///< inspect particle `index` (modulo the count)
        Home,       ///< back to the first scene, its spacing and settings, running, not recording; memory is sampled a few frames later
    };
    Kind kind = Kind::Reset;
    double value = 0.0;
    int index = 0;
    std::string name;
};

[[nodiscard]] std::string describe(const SoakAction& a);

/// The registered effects' parameters the panel shows a slider for: the soak's Param actions' targets.
[[nodiscard]] std::vector<EffectParam> soakParams();

class SoakPlan {
public:
    static constexpr int kActionEvery = 15;  ///< drawn frames between actions
    static constexpr int kHomeEvery = 300;   ///< drawn frames between returns home (the first after the tour)
    SoakPlan(std::uint64_t seed, std::vector<std::string> scenes);
    /// The action for drawn frame `frame`, if any (call once per frame, in order).
    [[nodiscard]] std::vector<SoakAction> at(int frame);

private:
    std::mt19937_64 rng_;
    std::vector<std::string> scenes_;
    double uniform(double lo, double hi);
    int pick(int n);
    /// A Param action: one of soakParams() to a value in its slider's range.
    template <class Slider>
    SoakAction paramAction(const Slider& slider);
};

/// Where this process's memory is, bytes, after malloc_trim gave back the free pages glibc holds (in
/// every arena, the middle of the heap too). The soak judges `own` (and `heapInUse`): the anonymous
/// pages of the mappings that belong to no file, i.e. the heap, the allocator's thread arenas and
/// mapped blocks, the threads' stacks and what the GL driver maps for itself. Left out are the
/// libraries' pages, file-backed or copied on write from them (their relocations: 8 MB of LLVM's, which
/// llvmpipe loads), fixed once loaded.
struct MemorySample {
    std::size_t resident = 0;       ///< every resident page (/proc/self/smaps's Rss, summed)
    std::size_t libraries = 0;      ///< the resident pages of file mappings, the copied-on-write ones included
    std::size_t own = 0;            ///< anonymous pages of the mappings of no file ([heap], [stack], unnamed)
    std::size_t allocatorFree = 0;  ///< freed memory glibc keeps in its arenas (mallinfo2's fordblks; not all resident)
    std::size_t heapInUse = 0;      ///< what the program holds from the allocator (uordblks + hblkhd), the driver's included
    std::size_t mappedBlocks = 0;   ///< of it, the blocks of 1 MB and more that glibc maps on their own (hblkhd)
    std::size_t imgui = 0;          ///< of it, Dear ImGui's (its windows' draw lists, the font atlas; see countImGuiMemory)
    /// Of it, what each of glibc's arenas holds (the blocks under 1 MB), MB: "0: 30.8, 2: 0.7, 3: 3.6"
    /// (arena 0 is the main thread's; the others are the solver's, OpenMP's and the driver's threads').
    std::string arenas;
};
[[nodiscard]] MemorySample sampleMemory();

/// The soak's judgement of its home visits' memory (docs/testing.md). After warm-up (the first visit
/// still fills the allocator's pools; the second is the reference):
///   own       the own memory's trend, the mean of the later half of the visits against the earlier half's;
///   heap      the largest growth of the heap in use less Dear ImGui's share, visit by visit (exact);
///   imgui     Dear ImGui's share at its largest: its draw lists keep the size of the busiest panel frame
///             (a cache with a ceiling, not a leak: judged against kImGuiCeiling, not as growth).
struct SoakMemoryVerdict {
    double own = 0.0, ownLargestVisit = 0.0, heap = 0.0, heapWithImGui = 0.0;  ///< growth, 0.05 = 5 %
    std::size_t imgui = 0;                                                      ///< bytes
    bool ok = true;
};
/// Growth the soak allows its own memory and its heap in use (less ImGui's) at home.
inline constexpr double kSoakMaxGrowth = 0.05;
/// Dear ImGui's share the soak allows at any visit: 1.2 MB at the start, 2.67 MB at the largest in 30
/// minutes (seed 3), so 4 MB.
inline constexpr std::size_t kImGuiCeiling = 4u << 20;
[[nodiscard]] SoakMemoryVerdict judgeSoakMemory(const std::vector<MemorySample>& visits);
/// Routes Dear ImGui's allocations through a counter that sampleMemory reads (MemorySample::imgui).
/// Call before ImGui::CreateContext.
void countImGuiMemory();
[[nodiscard]] std::size_t imguiMemoryInUse();  ///< bytes, since countImGuiMemory

}  // namespace sph::app
