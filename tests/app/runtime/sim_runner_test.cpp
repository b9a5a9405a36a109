// The solver thread as the window drives it: frames arrive in order, live parameter changes apply at
// the next step without a reset, a reset or a new particle set starts again, lockstep loses nothing.
#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "app/ui/panel.hpp"
#include "app/runtime/sim_runner.hpp"
#include "sim/scene/scene.hpp"

using namespace sph;
using namespace sph::app;

namespace {

// How long a test waits for the solver thread before it calls it a hang: a guard, not a measurement
// (the assertions are on what arrives). 20 s was too short under ThreadSanitizer on a loaded machine.
constexpr int kPatienceS = 300;

Scene freeFall() { return loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/free_fall.toml"); }
// The shipped tank at twice the spacing (1/8 of the particles): the same physics, quick to step.
Scene hydrostatic() {
    return loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/hydrostatic.toml", {"spacing=0.02", "h=0.03", "dt=0.0002"});
}

/// Waits (up to 20 s) for a frame satisfying `pred`.
template <class P>
bool waitFor(SimRunner& r, Snapshot& s, P pred) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kPatienceS);
    while (std::chrono::steady_clock::now() < deadline) {
        if (r.take(s) && pred(s)) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}

}  // namespace

TEST(SimRunner, StartsWithTheInitialStateAndPublishesFramesInOrder) {
    SimRunner r(freeFall(), 1.0 / 60.0, ColorQuantity::Speed, false);
    Snapshot s;
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot&) { return true; }));
    EXPECT_EQ(s.frame, 0);
    int last = 0;
    for (int k = 0; k < 5; ++k) {
        ASSERT_TRUE(waitFor(r, s, [&](const Snapshot& x) { return x.frame > last; }));
        EXPECT_NEAR(s.time_s, s.frame / 60.0, 1e-9) << "a frame is exactly 1/60 s of simulated time";
        last = s.frame;
    }
}

// Paced to real time: a cheap scene must not run in fast-forward.
TEST(SimRunner, NeverRunsFasterThanRealTime) {
    SimRunner r(freeFall(), 1.0 / 60.0, ColorQuantity::Speed, false);
    Snapshot s;
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot& x) { return x.frame >= 30; }));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_GE(wall, 0.45) << "30 frames of 1/60 s took only " << wall << " s of wall time";
}

TEST(SimRunner, LiveParametersApplyAtTheNextStepWithoutReset) {
    SimRunner r(hydrostatic(), 1.0 / 60.0, ColorQuantity::Speed, false);
    Snapshot s;
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot& x) { return x.frame >= 2; }));
    const std::uint64_t generation = s.generation;
    const int before = s.frame;
    SolverParams p = s.params;
    p.B *= 2.0f;
    p.mu = 1.0f;
    p.dt *= 0.5f;
    p.h *= 1.1f;
    p.adaptiveDt = false;  // so the step count is the fixed dt's (the adaptive one may cut it during sloshing)
    r.setParams(p);
    ASSERT_TRUE(waitFor(r, s, [&](const Snapshot& x) { return x.params == p && x.steps > 0; }));
    EXPECT_EQ(s.generation, generation) << "no reset";
    EXPECT_GT(s.frame, before) << "the frame count goes on";
    EXPECT_EQ(s.steps, static_cast<int>(std::ceil((1.0 / 60.0) / p.dt - 1e-9))) << "the new dt sets the steps";
}

TEST(SimRunner, ResetAndNewParticleSetStartAgainFromFrameZero) {
    SimRunner r(freeFall(), 1.0 / 60.0, ColorQuantity::Speed, false);
    Snapshot s;
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot& x) { return x.frame >= 3; }));
    const std::uint64_t g = s.generation;
    r.setPaused(true);
    r.reset();
    ASSERT_TRUE(waitFor(r, s, [&](const Snapshot& x) { return x.generation > g; }));
    EXPECT_EQ(s.frame, 0);
    EXPECT_EQ(s.time_s, 0.0);
    Scene denser = freeFall();
    denser.params.spacing *= 0.5f;
    const std::size_t n = denser.particleCount();
    r.loadScene(denser);
    ASSERT_TRUE(waitFor(r, s, [&](const Snapshot& x) { return x.generation > g + 1; }));
    EXPECT_EQ(s.positions.size(), n);
    EXPECT_EQ(s.frame, 0);
}

TEST(SimRunner, PausedRunnerStepsOneFrameAtATime) {
    SimRunner r(freeFall(), 1.0 / 60.0, ColorQuantity::Speed, true);
    Snapshot s;
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot&) { return true; }));
    r.requestStep();
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot& x) { return x.frame == 1; }));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_FALSE(r.take(s)) << "paused: nothing new without a step request";
    EXPECT_EQ(s.frame, 1);
}

TEST(SimRunner, EffectTogglesApplyLiveAndFreeTheStage) {
    SimRunner r(hydrostatic(), 1.0 / 60.0, ColorQuantity::Speed, true);
    Snapshot s;
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot&) { return true; }));
    r.setEffects({Effect::Gravity});
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot& x) { return x.effects.size() == 1; }));
    EXPECT_EQ(s.stages, (std::vector<Stage>{stageOf(Effect::Gravity), Stage::Integrate, Stage::Boundary}));
    EXPECT_FALSE(s.stats.densityErrAvgPct) << "no density stage, no density figures";
}

TEST(SimRunner, SurfaceIsComputedOnlyWhenEnabled) {
    SimRunner r(hydrostatic(), 1.0 / 60.0, ColorQuantity::Speed, true);
    Snapshot s;
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot&) { return true; }));
    EXPECT_FALSE(s.hasSurface);
    EXPECT_EQ(s.mesh.triangleCount(), 0u);
    SurfaceSettings on;
    on.enabled = true;
    r.setSurface(on);
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot& x) { return x.hasSurface; }));
    EXPECT_GT(s.mesh.triangleCount(), 100u);
    EXPECT_NEAR(s.surfaceStep_m, 0.5f * s.params.h, 1e-7f) << "default step h/2";
    r.setSurface(SurfaceSettings{});
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot& x) { return !x.hasSurface; }));
    EXPECT_EQ(s.mesh.triangleCount(), 0u);
}

// A new scene or a reset waits for no frame: the frame being computed ends at its next step. The
// lecture at a fixed 0.1 us step needs 166,667 steps of about 0.12 s for one frame (hours); before the
// solver's frame could be interrupted, a scene switch sat behind it (the soak's seed 7 sampled a home
// visit while the scene before still ran: issue 27). 30 s is a hang guard far below that frame's length.
TEST(SimRunner, ASceneSwitchTakesEffectDuringAFrameOfThousandsOfSteps) {
    Scene slow = loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/lecture.toml", {"dt=1e-7", "solver.adaptive_dt=false"});
    SimRunner r(slow, 1.0 / 60.0, ColorQuantity::Speed, false);
    Snapshot s;
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot& x) { return x.frame == 0; }));
    const std::uint64_t slowGeneration = s.generation;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // well inside its first frame
    const auto t0 = std::chrono::steady_clock::now();
    r.loadScene(freeFall());
    bool arrived = false;
    while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30) && !arrived)
        if (r.take(s) && s.generation != slowGeneration) arrived = true;
        else std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ASSERT_TRUE(arrived) << "the new scene had not started after 30 s";
    EXPECT_EQ(s.positions.size(), freeFall().particleCount()) << "the new scene's particles";
    // and a reset likewise
    Scene slowAgain = slow;
    r.loadScene(slowAgain);
    ASSERT_TRUE(waitFor(r, s, [&](const Snapshot& x) { return x.positions.size() == slow.particleCount(); }));
    const std::uint64_t g = s.generation;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const auto t1 = std::chrono::steady_clock::now();
    r.reset();
    arrived = false;
    while (std::chrono::steady_clock::now() - t1 < std::chrono::seconds(30) && !arrived)
        if (r.take(s) && s.generation != g) arrived = true;
        else std::this_thread::sleep_for(std::chrono::milliseconds(1));
    EXPECT_TRUE(arrived) << "the reset had not happened after 30 s";
}

// Edits queued for a scene do not reach the next one: a method switch sent while the solver was busy
// with a long frame, then a scene load, gave the new scene the old one's method and dt (the soak's
// seed 7: the home scene ran WCSPH at the dam break's 0.1 ms step, 167 steps a frame; issue 27).
TEST(SimRunner, ASceneLoadDropsTheEditsQueuedForTheSceneBefore) {
    Scene slow = loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/lecture.toml", {"dt=1e-7", "solver.adaptive_dt=false"});
    SimRunner r(slow, 1.0 / 60.0, ColorQuantity::Speed, false);
    Snapshot s;
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot& x) { return x.frame == 0; }));
    const std::uint64_t slowGeneration = s.generation;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // inside its first frame (hours long)
    SolverParams edited = slow.params;
    edited.method = PressureMethod::Dfsph;
    edited.B = 123.0f;
    r.setParams(edited);  // for the lecture, still waiting: the solver is inside a step
    const Scene next = hydrostatic();
    r.loadScene(next);
    ASSERT_TRUE(waitFor(r, s, [&](const Snapshot& x) { return x.generation != slowGeneration && x.frame >= 2; }));
    EXPECT_EQ(s.params.method, next.params.method);
    EXPECT_EQ(s.params.B, next.params.B);
    EXPECT_EQ(s.params.dt, next.params.dt);
}

namespace {

/// The hydrostatic tank with the guard at no halvings: a step it rejects stops the solver.
Scene brittleTank(const std::vector<std::string>& more = {}) {
    std::vector<std::string> o{"spacing=0.02", "h=0.03", "dt=0.0002", "solver.adaptive_dt=false", "solver.max_retries=0"};
    o.insert(o.end(), more.begin(), more.end());
    return loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/hydrostatic.toml", o);
}

template <class P>
bool waitUntil(P pred) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kPatienceS);
    while (std::chrono::steady_clock::now() < deadline) {
        if (pred()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}

}  // namespace

TEST(SimRunner, WithTheSafetyNetABlowUpGoesBackToTheLastStableStateWithItsSettings) {
    const Scene tank = brittleTank();
    SimRunner r(tank, 1.0 / 60.0, ColorQuantity::Speed, false, {}, true);
    Snapshot s;
    // settings that ran 60 frames: the state just before the next change is stable
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot& x) { return x.frame >= SimRunner::kProvenFrames + 5; }));
    SolverParams bad = tank.params;
    bad.dt = 0.01f;  // 50 times the tank's stable step, fixed: the first step is rejected
    r.setParams(bad);
    std::optional<SimRunner::Restored> back;
    ASSERT_TRUE(waitUntil([&] { return (back = r.takeRestored()).has_value(); }));
    EXPECT_NE(back->notice.find("blew up"), std::string::npos) << back->notice;
    EXPECT_EQ(back->notice.find('\n'), std::string::npos) << "one line";
    EXPECT_EQ(back->params.dt, tank.params.dt) << "the settings that ran stable";
    EXPECT_EQ(back->effects, tank.effects);
    EXPECT_EQ(r.restores(), 1);
    // and it goes on: frames keep coming, with the restored settings, and nothing stopped it
    const std::uint64_t g = s.generation;
    ASSERT_TRUE(waitFor(r, s, [&](const Snapshot& x) { return x.generation > g && x.steps > 0; }));
    const int frame = s.frame;
    ASSERT_TRUE(waitFor(r, s, [&](const Snapshot& x) { return x.frame >= frame + 5; }));
    EXPECT_EQ(s.params.dt, tank.params.dt);
    EXPECT_TRUE(r.error().empty()) << r.error();
    EXPECT_FALSE(r.paused());
}

TEST(SimRunner, WithoutTheSafetyNetABlowUpStopsTheRunAndSaysWhy) {
    const Scene tank = brittleTank();
    SimRunner r(tank, 1.0 / 60.0, ColorQuantity::Speed, false);
    Snapshot s;
    ASSERT_TRUE(waitFor(r, s, [](const Snapshot& x) { return x.frame >= 3; }));
    SolverParams bad = tank.params;
    bad.dt = 0.01f;
    r.setParams(bad);
    ASSERT_TRUE(waitUntil([&] { return !r.error().empty(); }));
    EXPECT_NE(r.error().find("blew up"), std::string::npos) << r.error();
    EXPECT_TRUE(r.paused());
    EXPECT_FALSE(r.takeRestored().has_value());
    EXPECT_EQ(r.restores(), 0);
}

TEST(SimRunner, TheSafetyNetGoesBackOnceAndStopsIfTheSameSettingsBlowUpAgain) {
    // a scene whose own settings blow up in its first frame: back to frame 0 once, then it stops
    const Scene doomed = brittleTank({"dt=0.01"});
    SimRunner r(doomed, 1.0 / 60.0, ColorQuantity::Speed, false, {}, true);
    ASSERT_TRUE(waitUntil([&] { return !r.error().empty(); }));
    EXPECT_EQ(r.restores(), 1);
    EXPECT_TRUE(r.paused());
    EXPECT_NE(r.error().find("blew up"), std::string::npos) << r.error();
}

// The single-thread page's runner: no thread of its own, so nothing happens between pumps; a pump runs
// the due frames (never ahead of real time), applies commands, and gives the same frames as the
// threaded runner (the same solver, the same fixed 1/60 s a frame).
TEST(SimRunner, InlineRunnerAdvancesOnlyWhenPumpedAndMatchesTheThreadedOne) {
    SimRunner inlined(freeFall(), 1.0 / 60.0, ColorQuantity::Speed, false, {}, false, true);
    ASSERT_TRUE(inlined.runsInline());
    Snapshot s;
    ASSERT_TRUE(inlined.take(s));
    EXPECT_EQ(s.frame, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_FALSE(inlined.take(s)) << "an inline runner must not run between pumps";
    // pumped like the page's frames: never faster than real time
    const auto t0 = std::chrono::steady_clock::now();
    int frames = 0;
    while (frames < 12) {
        inlined.pump(0.05);
        if (inlined.take(s)) frames = s.frame;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // the pacing lets a late runner catch up by a frame or two (as the threaded one: NeverRunsFasterThanRealTime)
    EXPECT_GE(wall, 9 / 60.0) << "12 frames of 1/60 s took only " << wall << " s";
    // paused: a pump does nothing but a requested step
    inlined.setPaused(true);
    inlined.pump(0.05);
    inlined.take(s);
    const int at = s.frame;
    inlined.pump(0.05);
    EXPECT_FALSE(inlined.take(s));
    inlined.requestStep();
    inlined.pump(0.05);
    ASSERT_TRUE(inlined.take(s));
    EXPECT_EQ(s.frame, at + 1);

    // the threaded runner's frame of the same number has the same particles
    SimRunner threaded(freeFall(), 1.0 / 60.0, ColorQuantity::Speed, false);
    Snapshot t;
    ASSERT_TRUE(waitFor(threaded, t, [&](const Snapshot& x) { return x.frame >= s.frame; }));
    ASSERT_EQ(t.frame, s.frame) << "frames are taken one by one here: the threaded runner ran past";
    ASSERT_EQ(t.positions.size(), s.positions.size());
    for (std::size_t i = 0; i < s.positions.size(); ++i) ASSERT_EQ(t.positions[i], s.positions[i]) << "particle " << i;
}
