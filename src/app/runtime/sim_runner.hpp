#pragma once
// The solver on its own thread. It advances a fixed amount of simulated time per frame (1/fps s, never
// the measured frame time) and publishes each frame as a Snapshot; the render thread takes the newest
// one when it draws. Three snapshots rotate (being filled, ready, being drawn), so neither thread ever
// waits for the other -- except in lockstep (recording), where the solver waits until the drawing side
// has taken each frame, so a recording gets every simulated frame exactly once.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "app/runtime/frame_snapshot.hpp"
#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"

namespace sph::app {

class SimRunner {
public:
    /// The build's choice: the solver on its own thread (desktop, threaded page), or inline on the
    /// drawing side's (the single-thread page; sim_runner_mode_*.cpp).
    static const bool kInline;

    /// With `safetyNet`, a blow-up in the window goes back to a stable state (see takeRestored).
    /// `runInline`: pump() runs the solver on the caller's thread instead of a thread of its own.
    SimRunner(Scene scene, double frameSeconds, ColorQuantity quantity, bool startPaused, SurfaceSettings surface = {},
              bool safetyNet = false, bool runInline = kInline);
    ~SimRunner();
    SimRunner(const SimRunner&) = delete;
    SimRunner& operator=(const SimRunner&) = delete;

    // Commands: thread-safe, applied between steps.
    void setPaused(bool paused);
    [[nodiscard]] bool paused() const { return paused_.load(); }
    void requestStep();                        ///< one frame, while paused
    void reset();                              ///< back to the scene's initial particles (keeps live parameter edits)
    /// A new particle set: the new scene, from its start. Parameter and effect edits and play commands
    /// still queued for the scene before are dropped (they were the old particle set's).
    void loadScene(Scene scene);
    void setParams(const SolverParams& p);     ///< at the next step, no reset (spacing excluded)
    void setEffects(std::vector<Effect> effects);
    void setQuantity(ColorQuantity q);
    /// Whether (and how) each published frame carries the fluid surface; only computed when enabled.
    void setSurface(const SurfaceSettings& s);
    void setLockstep(bool on);
    /// A play command (mouse force, shake, obstacle drag): run on the solver between frames, in order.
    void play(std::function<void(Solver&)> command);

    /// Swaps the newest unseen frame into `into`. Returns false (and leaves `into` alone) if none is new.
    bool take(Snapshot& into);
    /// Whether a frame is waiting to be taken.
    [[nodiscard]] bool hasNew() const;
    /// The scene being simulated (with the spacing and parameters it was started from).
    [[nodiscard]] Scene scene() const;
    /// Simulated seconds per wall second over the last second of running (0 while paused).
    [[nodiscard]] double realTimeRatio() const { return ratio_.load(); }
    /// The last solver failure (an exception from a step), or "".
    [[nodiscard]] std::string error() const;

    /// The window's safety net (off by default: headless runs and comparisons show a blow-up as it
    /// is; see the constructor). When the blow-up guard gives up, the run goes back to its last stable checkpoint, with the
    /// settings that produced it, and goes on; error() stays empty. A checkpoint is stable when its
    /// settings ran kProvenFrames frames without a failure: the state just before a change of settings
    /// that ran that long, or one taken kProvenFrames frames after such a change and itself followed by
    /// kProvenFrames good frames; a scene's frame 0 is one. If the run fails again before any new
    /// checkpoint or change of settings, it stops as without the net (error(), paused).
    struct Restored {
        std::string notice;  ///< one line: when and why it blew up, to when it went back
        SolverParams params; ///< the settings it went back to (the panel takes them)
        std::vector<Effect> effects;
    };
    /// The last restore not taken yet.
    [[nodiscard]] std::optional<Restored> takeRestored();
    /// Restores since the runner started.
    [[nodiscard]] int restores() const { return restores_.load(); }
    static constexpr int kProvenFrames = 60;

    /// Whether the solver runs on the drawing side's thread (the single-thread page: kInline), advanced
    /// by pump() instead of its own thread.
    [[nodiscard]] bool runsInline() const { return inline_; }
    /// Inline only (else nothing): applies the commands and runs due frames, at most as many as fit in
    /// `budgetSeconds` of wall time (at least one when one is due), never ahead of real time.
    void pump(double budgetSeconds);

private:
    using Clock = std::chrono::steady_clock;
    /// What one turn of the solver does: the commands taken, and whether it runs a frame.
    struct Turn {
        std::optional<Scene> scene;
        std::optional<SolverParams> params;
        std::optional<std::vector<Effect>> effects;
        std::vector<std::function<void(Solver&)>> play;
        bool reset = false, republish = false, doFrame = false;
    };
    /// Real-time pacing and the ratio's window.
    struct Pace {
        Clock::time_point windowStart = Clock::now(), nextDue = windowStart;
        double windowSim = 0.0;
    };
    [[nodiscard]] bool hasWork() const;  ///< under mutex_
    Turn takeTurn();                     ///< under mutex_
    /// Runs a turn (solver side, without the lock); true if it ran a frame.
    bool runTurn(Turn& t);
    void run();
    void publish(int steps);
    void restart(Scene scene);
    /// Whether these edits change the solver's settings.
    [[nodiscard]] bool changes(const std::optional<SolverParams>& params, const std::optional<std::vector<Effect>>& effects) const;
    /// Before a change of settings: the state of the settings before it becomes the stable
    /// checkpoint if they ran kProvenFrames frames.
    void beforeChange();
    /// After a good frame: the checkpoints' schedule.
    void afterGoodFrame();
    /// After a failed frame: back to the stable checkpoint (true), or false if the net is off or was
    /// just used.
    bool recover();

    const double frameSeconds_;
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    // commands, under mutex_
    std::optional<Scene> pendingScene_;
    bool pendingReset_ = false;
    std::optional<SolverParams> pendingParams_;
    std::optional<std::vector<Effect>> pendingEffects_;
    bool republish_ = false;
    std::vector<std::function<void(Solver&)>> pendingPlay_;
    int stepRequests_ = 0;
    bool lockstep_ = false;
    bool quit_ = false;
    ColorQuantity quantity_;
    SurfaceSettings surface_;
    std::string error_;
    const bool safetyNet_;
    std::optional<Restored> restored_;
    // published frames, under mutex_
    std::unique_ptr<Snapshot> ready_;
    bool readyNew_ = false;

    std::atomic<bool> paused_;
    /// A new scene or a reset is waiting, or the runner is quitting: the frame being computed ends at its
    /// next step (it would be thrown away), so a scene switch (or closing the window) takes effect at
    /// once even during a frame of thousands of steps.
    std::atomic<bool> interrupt_{false};
    std::atomic<double> ratio_{0.0};
    std::atomic<int> restores_{0};
    // owned by the solver thread
    Scene scene_;
    std::unique_ptr<Solver> solver_;
    std::unique_ptr<Snapshot> work_;
    surface::ScalarGrid surfaceGrid_;
    std::uint64_t generation_ = 0;
    int frame_ = 0;
    // the safety net's checkpoints (solver thread)
    std::optional<Solver::Checkpoint> stable_, candidate_;
    int sinceChange_ = 0;  // good frames since the last change of settings, scene start or restore
    bool justRestored_ = false;
    Pace pace_;
    const bool inline_;
    std::thread thread_;
};

}  // namespace sph::app
