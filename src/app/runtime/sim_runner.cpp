#include "app/runtime/sim_runner.hpp"

#include <chrono>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <utility>

namespace sph::app {

SimRunner::SimRunner(Scene scene, double frameSeconds, ColorQuantity quantity, bool startPaused, SurfaceSettings surface, bool safetyNet,
                     bool runInline)
    : frameSeconds_(frameSeconds), quantity_(quantity), surface_(surface), safetyNet_(safetyNet), ready_(std::make_unique<Snapshot>()),
      paused_(startPaused),
      work_(std::make_unique<Snapshot>()),
      inline_(runInline) {
    restart(std::move(scene));
    publish(0);
    if (!inline_) thread_ = std::thread([this] { run(); });
}

SimRunner::~SimRunner() {
    {
        std::lock_guard lock(mutex_);
        quit_ = true;
        interrupt_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void SimRunner::restart(Scene scene) {
    {
        std::lock_guard lock(mutex_);
        error_.clear();
    }
    auto solver = std::make_unique<Solver>(scene.setup());
    {
        std::lock_guard lock(mutex_);  // scene() reads it from the drawing side
        scene_ = std::move(scene);
    }
    solver_ = std::move(solver);
    solver_->prime();
    ++generation_;
    frame_ = 0;
    if (safetyNet_) stable_ = solver_->checkpoint();  // the scene's own start
    candidate_.reset();
    sinceChange_ = 0;
    justRestored_ = false;
}

bool SimRunner::changes(const std::optional<SolverParams>& params, const std::optional<std::vector<Effect>>& effects) const {
    if (effects && *effects != solver_->effects()) return true;
    if (!params) return false;
    SolverParams p = *params;
    p.spacing = solver_->params().spacing;  // fixed by the particle set (Solver::setParams)
    return !(p == solver_->params());
}

void SimRunner::beforeChange() {
    if (!safetyNet_) return;
    if (sinceChange_ >= kProvenFrames) stable_ = solver_->checkpoint();
    candidate_.reset();
    sinceChange_ = 0;
    justRestored_ = false;
}

void SimRunner::afterGoodFrame() {
    if (!safetyNet_ || ++sinceChange_ % kProvenFrames != 0) return;
    if (candidate_) {
        stable_ = std::move(candidate_);
        justRestored_ = false;
    }
    candidate_ = solver_->checkpoint();
}

bool SimRunner::recover() {
    if (!safetyNet_ || !stable_ || justRestored_) return false;
    char notice[160];
    std::snprintf(notice, sizeof notice, "the simulation blew up at t = %.3f s; back to t = %.3f s with the settings that ran stable there",
                  solver_->time(), stable_->time);
    std::string line = notice;
    line += " (" + solver_->failure() + ")";
    solver_->restore(*stable_);
    solver_->prime();
    candidate_.reset();
    sinceChange_ = 0;
    justRestored_ = true;
    ++generation_;  // time went back: the panel's plots start again
    ++restores_;
    std::lock_guard lock(mutex_);
    restored_ = Restored{std::move(line), solver_->params(), solver_->effects()};
    return true;
}

std::optional<SimRunner::Restored> SimRunner::takeRestored() {
    std::lock_guard lock(mutex_);
    return std::exchange(restored_, std::nullopt);
}

void SimRunner::publish(int steps) {
    ColorQuantity q;
    SurfaceSettings surface;
    {
        std::lock_guard lock(mutex_);
        q = quantity_;
        surface = surface_;
    }
    fillSnapshot(*solver_, q, frame_, steps, generation_, *work_);
    computeSurface(*solver_, surface, surfaceGrid_, *work_);
    std::unique_lock lock(mutex_);
    // In lockstep the previous frame must have been taken first: no frame is ever overwritten unseen.
    if (!inline_) cv_.wait(lock, [&] { return !lockstep_ || !readyNew_ || quit_; });
    std::swap(work_, ready_);
    readyNew_ = true;
}

bool SimRunner::hasWork() const {
    return quit_ || !paused_ || stepRequests_ > 0 || pendingScene_ || pendingReset_ || pendingParams_ || pendingEffects_ || republish_ ||
           !pendingPlay_.empty();
}

SimRunner::Turn SimRunner::takeTurn() {
    Turn t;
    t.scene.swap(pendingScene_);
    t.params.swap(pendingParams_);
    t.effects.swap(pendingEffects_);
    t.reset = std::exchange(pendingReset_, false);
    interrupt_ = false;
    t.play.swap(pendingPlay_);
    t.republish = std::exchange(republish_, false);
    if (!paused_) {
        t.doFrame = true;
    } else if (stepRequests_ > 0) {
        --stepRequests_;
        t.doFrame = true;
    }
    return t;
}

bool SimRunner::runTurn(Turn& t) {
    try {
        if (t.scene || t.reset) {
            // A reset: the scene's particles again, with the parameters and effects as the user has set them.
            Scene s = t.scene ? std::move(*t.scene) : scene_;
            if (!t.scene) {
                s.params = solver_->params();
                s.effects = solver_->effects();
            }
            restart(std::move(s));
            // its initial state at once: the drawing side need not wait for the first frame (which
            // may be long) to show that the scene changed
            publish(0);
        }
        for (auto& command : t.play) command(*solver_);
        if (!t.play.empty() && !t.doFrame) t.republish = true;  // a drag or a marker shows while paused
        if (changes(t.params, t.effects)) beforeChange();
        if (t.params) solver_->setParams(*t.params);
        if (t.effects) solver_->setEffects(*t.effects);
        if (t.params || t.effects) {
            solver_->prime();
            t.republish = true;
        }
        if (!t.doFrame) {
            if (t.republish) publish(0);
            pace_ = Pace{};
            ratio_ = 0.0;
            return false;
        }
        solver_->resetTimers();
        const int steps = solver_->advance(frameSeconds_, &interrupt_);
        if (solver_->interrupted()) return false;  // a restart is waiting: this frame would be thrown away
        const bool failed = solver_->failed();
        if (failed && !recover()) {
            // The guard gave up: keep the last good state on screen, paused, and say why.
            std::lock_guard lock(mutex_);
            error_ = "the simulation blew up at t = " + std::to_string(solver_->time()) + " s: " + solver_->failure() +
                     ". Lower dt or B, or tick adaptive dt, then Reset.";
            paused_ = true;
        } else if (!failed) {
            afterGoodFrame();
        }
        ++frame_;
        pace_.windowSim += frameSeconds_;
        publish(steps);
        // Never faster than real time: a cheap scene plays at its true speed, not in fast-forward.
        // (Slower than real time when a frame costs more; the drawing side stays smooth either way.)
        const auto now = Clock::now();
        const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(frameSeconds_));
        pace_.nextDue = std::max(pace_.nextDue + period, now - period);
        const double wall = std::chrono::duration<double>(now - pace_.windowStart).count();
        if (wall >= 0.5) {
            ratio_ = pace_.windowSim / wall;
            pace_.windowSim = 0.0;
            pace_.windowStart = now;
        }
        return true;
    } catch (const std::exception& e) {
        std::lock_guard lock(mutex_);
        error_ = e.what();
        paused_ = true;
        return false;
    }
}

void SimRunner::run() {
    for (;;) {
        Turn t;
        {
            std::unique_lock lock(mutex_);
            cv_.wait(lock, [&] { return hasWork(); });
            if (quit_) return;
            t = takeTurn();
        }
        if (runTurn(t) && pace_.nextDue > Clock::now()) {
            std::unique_lock lock(mutex_);
            cv_.wait_until(lock, pace_.nextDue, [&] {
                return quit_ || paused_ || pendingScene_ || pendingReset_ || pendingParams_ || pendingEffects_ || republish_;
            });
        }
    }
}

void SimRunner::pump(double budgetSeconds) {
    if (!inline_) return;
    const auto start = Clock::now();
    do {
        Turn t;
        {
            std::lock_guard lock(mutex_);
            if (!hasWork()) return;
            if (!paused_ && stepRequests_ == 0 && pace_.nextDue > Clock::now()) return;  // ahead of real time
            if (lockstep_ && readyNew_) return;  // the frame before is not taken yet
            t = takeTurn();
        }
        if (!runTurn(t)) return;
    } while (std::chrono::duration<double>(Clock::now() - start).count() < budgetSeconds);
}

void SimRunner::setPaused(bool paused) {
    {
        std::lock_guard lock(mutex_);
        paused_ = paused;
    }
    cv_.notify_all();
}

void SimRunner::requestStep() {
    {
        std::lock_guard lock(mutex_);
        ++stepRequests_;
    }
    cv_.notify_all();
}

void SimRunner::reset() {
    {
        std::lock_guard lock(mutex_);
        pendingReset_ = true;
        interrupt_ = true;
    }
    cv_.notify_all();
}

void SimRunner::loadScene(Scene scene) {
    {
        std::lock_guard lock(mutex_);
        pendingScene_ = std::move(scene);
        // what was queued for the scene before is not the new one's: parameters edited for the old
        // particle set (a method switch on the dam break reached the next scene, which then ran WCSPH at
        // the dam break's dt: issue 27), gestures and pins of its particles
        pendingParams_.reset();
        pendingEffects_.reset();
        pendingPlay_.clear();
        interrupt_ = true;
    }
    cv_.notify_all();
}

void SimRunner::setParams(const SolverParams& p) {
    {
        std::lock_guard lock(mutex_);
        pendingParams_ = p;
    }
    cv_.notify_all();
}

void SimRunner::setEffects(std::vector<Effect> effects) {
    {
        std::lock_guard lock(mutex_);
        pendingEffects_ = std::move(effects);
    }
    cv_.notify_all();
}

void SimRunner::setQuantity(ColorQuantity q) {
    {
        std::lock_guard lock(mutex_);
        quantity_ = q;
        republish_ = true;
    }
    cv_.notify_all();
}

void SimRunner::setSurface(const SurfaceSettings& s) {
    {
        std::lock_guard lock(mutex_);
        surface_ = s;
        republish_ = true;
    }
    cv_.notify_all();
}

void SimRunner::play(std::function<void(Solver&)> command) {
    {
        std::lock_guard lock(mutex_);
        pendingPlay_.push_back(std::move(command));
    }
    cv_.notify_all();
}

void SimRunner::setLockstep(bool on) {
    {
        std::lock_guard lock(mutex_);
        lockstep_ = on;
    }
    cv_.notify_all();
}

bool SimRunner::take(Snapshot& into) {
    {
        std::lock_guard lock(mutex_);
        if (!readyNew_) return false;
        std::swap(into, *ready_);
        readyNew_ = false;
    }
    cv_.notify_all();
    return true;
}

bool SimRunner::hasNew() const {
    std::lock_guard lock(mutex_);
    return readyNew_;
}

Scene SimRunner::scene() const {
    std::lock_guard lock(mutex_);
    return scene_;
}

std::string SimRunner::error() const {
    std::lock_guard lock(mutex_);
    return error_;
}

}  // namespace sph::app
