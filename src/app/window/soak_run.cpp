// The soak test's window side (soak_run.hpp); the plan itself is soak.cpp's.
#include "app/window/soak_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <glm/vector_relational.hpp>

#include "app/runtime/assets.hpp"
#include "app/window/demo.hpp"
#include "app/window/soak.hpp"

namespace sph::app {

/// The soak test in the window (--soak FRAMES): applies SoakPlan's actions through the same paths the
/// panel, the keys and the mouse use, checks every new frame (finite, inside the domain, the solver
/// running) and samples the resident memory after each return home.
struct SoakRun::State {
    State(const Options& o, const Scene& home) : plan_(o.soakSeed, soakScenes()), home_(home), frames_(o.soak) {
        baseSpacing_ = home.params.spacing;
    }

    void frame(Demo& d, int drawn) {
        check(d);
        if (pushUntil_ >= 0 && drawn >= pushUntil_) {
            d.releasePointer();
            pushUntil_ = -1;
        }
        // The visit is sampled at one state: the home scene after exactly kSettleFrames frames, paused
        // there (a new generation, and its frame). A long frame of the scene before (a viscous one at a
        // tiny step) can hold the solver thread for seconds after the home action; sampled then, the old
        // scene's arrays counted as memory kept at home (17 MB on seed 7's fourth visit). Sampled while
        // it ran, how far home had got when the samples were taken depended on the walk's pace (its
        // foam, the solver's scratch of a step in flight); paused at one frame, every visit is the
        // same state. The plan's actions wait.
        if (waitingHome_ >= 0 && d.snap.generation != homeGeneration_ && d.snap.frame == kSettleFrames) {
            if (drawn - waitingHome_ > 2 * SoakPlan::kActionEvery)
                std::printf("soak: frame %d: the home scene ran its first %d frames %d drawn frames after the home action\n", drawn,
                            kSettleFrames, drawn - waitingHome_);
            waitingHome_ = -1;
            sampleAt_ = drawn;
            samples_ = 0;
        }
        // A visit's figure is the least of kSamples samples kSampleEvery frames apart: what is in
        // flight (a snapshot, the solver's scratch of a step) comes and goes, a leak raises the floor.
        if (sampleAt_ >= 0 && drawn >= sampleAt_) {
            const MemorySample m = sampleMemory();
            if (samples_ == 0 || m.own < visit_.own) visit_ = m;
            sampleAt_ = ++samples_ < kSamples ? drawn + kSampleEvery : -1;
            if (sampleAt_ < 0) {
                d.runner->setPaused(false);  // the visit's state was sampled: the walk goes on from it
                visits_.push_back(visit_);
                std::printf("soak: frame %d home visit %zu: own %.1f MB, heap in use %.1f MB (%.1f in blocks of 1 MB and more, %.2f Dear ImGui's; "
                            "by arena: %s; resident %.1f MB: libraries %.1f, allocator's free %.1f; least of %d samples)\n",
                            drawn, visits_.size(), mb(visit_.own), mb(visit_.heapInUse), mb(visit_.mappedBlocks), mb(visit_.imgui),
                            visit_.arenas.c_str(), mb(visit_.resident), mb(visit_.libraries), mb(visit_.allocatorFree), kSamples);
            }
        }
        for (SoakAction& a : plan_.at(drawn)) deferred_.push_back(std::move(a));
        // nothing is done while a home visit waits for its scene or its samples
        while (!deferred_.empty() && waitingHome_ < 0 && sampleAt_ < 0) {
            const SoakAction a = std::move(deferred_.front());
            deferred_.pop_front();
            ++actions_;
            apply(d, a, drawn);
        }
        if (drawn + 1 >= frames_) glfwSetWindowShouldClose(d.window, GLFW_TRUE);
    }

    /// Prints the summary; returns the exit code (0, or 1 if an invariant broke).
    int finish(Demo& d) {
        check(d);
        const SoakMemoryVerdict v = judgeSoakMemory(visits_);
        double resident = 0.0;  // printed, not judged: the libraries' and the driver's pages are in it
        for (std::size_t k = 2; k < visits_.size(); ++k)
            resident = std::max(resident, static_cast<double>(visits_[k].resident) / static_cast<double>(visits_[1].resident) - 1.0);
        std::printf("soak: %d frames checked, %d actions, %zu home visits, own memory at home %.1f -> %.1f MB (later half of the visits "
                    "%+.1f %% on the earlier half after warm-up, single visits up to %+.1f %%), heap in use less Dear ImGui's %+.1f %% "
                    "(max growth after warm-up; %+.1f %% with it), Dear ImGui's at most %.2f MB (ceiling %.0f MB), resident %+.1f %% "
                    "(not judged), %d non-finite, %d outside the domain, %d solver stops, %d restores\n",
                    checked_, actions_, visits_.size(), visits_.empty() ? 0.0 : mb(visits_.front().own), visits_.empty() ? 0.0 : mb(visits_.back().own),
                    100.0 * v.own, 100.0 * v.ownLargestVisit, 100.0 * v.heap, 100.0 * v.heapWithImGui, mb(v.imgui), mb(kImGuiCeiling),
                    100.0 * resident, nonFinite_, outside_, stops_, restores_);
        const bool ok = nonFinite_ == 0 && outside_ == 0 && stops_ == 0 && restores_ == 0 && v.ok;
        if (!ok) std::printf("soak: FAILED\n");
        return ok ? 0 : 1;
    }

    static double mb(std::size_t bytes) { return static_cast<double>(bytes) / 1048576.0; }

    static std::vector<std::string> soakScenes() {
        // the shipped scenes that play near real time (the lecture's 64,000 particles would slow the walk)
        return {"splash", "dam_break", "hydrostatic", "free_fall", "droplet", "fountain", "ball_drop", "obstacle_dam", "slosh"};
    }

    void check(Demo& d) {
        if (d.snap.generation == lastGeneration_ && d.snap.frame == lastFrame_) return;
        lastGeneration_ = d.snap.generation;
        lastFrame_ = d.snap.frame;
        ++checked_;
        const Box& box = d.snap.domain;  // the solver's that made the frame (a new scene may be on its way)
        const float slack = 1e-4f;
        int bad = 0, out = 0;
        for (const glm::vec3& x : d.snap.positions) {
            if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) ++bad;
            else if (glm::any(glm::lessThan(x, box.min - slack)) || glm::any(glm::greaterThan(x, box.max + slack))) ++out;
        }
        if (!std::isfinite(d.snap.stats.kineticEnergyJ) || !std::isfinite(d.snap.stats.maxSpeedMps)) ++bad;
        if (bad || out) std::printf("soak: frame %d (generation %llu): %d non-finite, %d outside\n", d.snap.frame,
                                    static_cast<unsigned long long>(d.snap.generation), bad, out);
        nonFinite_ += bad;
        outside_ += out;
        const std::string err = d.runner->error();
        if (!err.empty() && err != lastError_) {
            ++stops_;
            std::printf("soak: the solver stopped: %s\n", err.c_str());
        }
        lastError_ = err;
        // the window's safety net caught a blow-up: the run went on, but the guard ran out of halvings
        if (const int r = d.runner->restores(); r != restores_) {
            std::printf("soak: frame %d: the run went back to a stable state (%d so far)\n", d.snap.frame, r);
            restores_ = r;
        }
    }

    /// A live change as the panel makes it: its rules for h's support and a fixed dt apply.
    void live(Demo& d) {
        if (const std::string n = keepSupportValid(d.params, d.scene.params.spacing); !n.empty()) d.say(n);
        if (const std::string n = keepStiffnessAboveEffects(d.params, d.effects); !n.empty()) d.say(n);
        if (d.params.method == PressureMethod::Wcsph && !d.params.adaptiveDt) {
            if (const std::string n = keepDtStable(d.params, d.effects); !n.empty()) d.say(n);
        }
        d.runner->setParams(d.params);
    }

    void apply(Demo& d, const SoakAction& a, int drawn) {
        using K = SoakAction::Kind;
        std::printf("soak: frame %d: %s\n", drawn, describe(a).c_str());
        switch (a.kind) {
            case K::H: d.params.h = static_cast<float>(a.value) * d.scene.params.spacing; live(d); break;
            case K::B: d.params.B = static_cast<float>(a.value); live(d); break;
            case K::Param: setParamValue(d.params, *soakParams().at(static_cast<std::size_t>(a.index)).spec, static_cast<float>(a.value)); live(d); break;
            case K::Dt: d.params.dt = static_cast<float>(a.value); live(d); break;
            case K::Kernel: d.params.kernel = static_cast<KernelKind>(a.index); live(d); break;
            case K::Method: d.params.method = static_cast<PressureMethod>(a.index); live(d); break;
            case K::Walls: d.params.boundary = static_cast<BoundaryMethod>(a.index); live(d); break;
            case K::Effect: {
                const Effect e = listableEffects()[static_cast<std::size_t>(a.index)];
                const auto it = std::find(d.effects.begin(), d.effects.end(), e);
                if (it != d.effects.end()) d.effects.erase(it);
                else d.effects.push_back(e);
                d.runner->setEffects(d.effects);
                break;
            }
            case K::Reset: d.handle(Key::Reset); break;
            case K::Spacing: d.changeSpacing(static_cast<float>(a.value) * baseSpacing_); break;
            case K::Scene: {
                Scene s = loadScene(resolveScene(a.name));
                baseSpacing_ = s.params.spacing;
                d.applyScene(std::move(s));
                break;
            }
            case K::Record: d.handle(Key::Record); break;
            case K::Screenshot: d.handle(Key::Screenshot); break;
            case K::Pause: d.handle(Key::Pause); break;
            case K::Push: {
                int ww = 0, wh = 0;
                glfwGetWindowSize(d.window, &ww, &wh);
                d.drag = Demo::Drag::Push;
                d.pointerAt(0.5 * ww, 0.5 * wh);
                d.drag = Demo::Drag::None;
                pushUntil_ = drawn + static_cast<int>(a.value * 60.0);
                break;
            }
            case K::Pin: d.pin(static_cast<std::uint32_t>(a.index % std::max<std::size_t>(1, d.scene.particleCount()))); break;
            case K::Home:
                // home is the same state every visit: the first scene kSettleFrames frames in, paused
                // there until sampled, not recording (a recorder's queue of frames in flight is not
                // memory kept), nothing pinned
                if (d.recorder) d.toggleRecording();
                d.pin(std::nullopt);
                baseSpacing_ = home_.params.spacing;
                homeGeneration_ = d.snap.generation;
                d.runner->setPaused(true);
                d.applyScene(home_);
                for (int k = 0; k < kSettleFrames; ++k) d.runner->requestStep();
                waitingHome_ = drawn;
                break;
        }
    }

    SoakPlan plan_;
    Scene home_;
    int frames_;
    float baseSpacing_ = 0.0f;
    int pushUntil_ = -1, sampleAt_ = -1;
    int waitingHome_ = -1;                  // the drawn frame of the home action, while its scene has not run yet
    std::uint64_t homeGeneration_ = 0;      // the snapshots' generation before it
    std::deque<SoakAction> deferred_;       // the plan's actions while a visit waits or samples
    static constexpr int kSettleFrames = 30;  // simulated frames of the home scene before the first sample
    static constexpr int kSamples = 4, kSampleEvery = 8;
    int samples_ = 0;
    MemorySample visit_;
    std::vector<MemorySample> visits_;
    int actions_ = 0, checked_ = 0, nonFinite_ = 0, outside_ = 0, stops_ = 0, restores_ = 0;
    std::uint64_t lastGeneration_ = ~std::uint64_t{0};
    int lastFrame_ = -1;
    std::string lastError_;
};


SoakRun::SoakRun(const Options& o, const Scene& home) : s_(std::make_unique<State>(o, home)) {}
SoakRun::~SoakRun() = default;
void SoakRun::frame(Demo& d, int drawn) { s_->frame(d, drawn); }
int SoakRun::finish(Demo& d) { return s_->finish(d); }

}  // namespace sph::app
