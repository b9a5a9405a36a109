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

/// Where this process's memory is, bytes, after malloc_trim returned what glibc can give back.
/// The soak judges `own()`: the anonymous resident pages less what the allocator keeps free for reuse.
/// Neither of the two left out is the program's: the file-backed pages are the libraries' code and
/// read-only data (shared, reclaimable), and glibc keeps freed memory at the top of a thread's arena
/// resident (malloc_trim does not shrink a thread arena), so the resident set rose by up to 10 MB when
/// the solver thread had freed a large scene's arrays, with the heap in use unchanged (issue 27).
struct MemorySample {
    std::size_t resident = 0;       ///< every resident page (/proc/self/smaps_rollup's Rss)
    std::size_t anonymous = 0;      ///< anonymous pages: the heap, mmapped blocks, thread stacks, the GL driver's buffers
    std::size_t allocatorFree = 0;  ///< freed memory the allocator keeps in its arenas (mallinfo2's fordblks)
    std::size_t heapInUse = 0;      ///< what the program holds from the allocator (uordblks + hblkhd)
    [[nodiscard]] std::size_t file() const { return resident > anonymous ? resident - anonymous : 0; }
    [[nodiscard]] std::size_t own() const { return anonymous > allocatorFree ? anonymous - allocatorFree : 0; }
};
[[nodiscard]] MemorySample sampleMemory();

}  // namespace sph::app
