#pragma once
// The panel's rules, apart from any drawing: what a setting costs before it runs, the stability rules
// the panel keeps (a fixed dt within its limits, h's support within the kernel's range), the tank's
// tilt, and the history of the settings tried this session with what each cost and bought. The panel
// (panel.cpp), the window, the soak test and headless runs share them.

#include <optional>
#include <string>
#include <vector>

#include "app/runtime/frame_snapshot.hpp"
#include "sim/effects/effect.hpp"
#include "sim/solver_params.hpp"

namespace sph::app {

/// The player's knobs (the Play section; the window's gestures and keys use them).
struct PlaySettings {
    float pointerRadius_m = 0.12f;  ///< the mouse force's reach about the cursor's ray
    float pointerStrength = 40.0f;  ///< its acceleration on the ray, m/s^2 (push; a pull uses the opposite)
    float tiltX_deg = 0.0f;         ///< the tank's tilt about x (Up/Down keys)
    float tiltY_deg = 0.0f;         ///< ... about y (Left/Right keys)
    float gravity = 9.81f;          ///< |g| of the scene (tilting keeps it)
};
/// Gravity of the tilted tank, applied to `p` (returns true if it changed).
bool applyTilt(const PlaySettings& play, SolverParams& p);
inline constexpr float kMaxTiltDeg = 30.0f;

/// A parameter set the user ran this session, with what it cost and bought (averaged over its frames).
struct TriedSetting {
    std::string scene;
    SolverParams params;
    double errorSum = 0.0, costSum = 0.0;  ///< average compression (%) and ms of solver per simulated second
    int frames = 0;
    [[nodiscard]] double error() const { return frames ? errorSum / frames : 0.0; }
    [[nodiscard]] double cost() const { return frames ? costSum / frames : 0.0; }
    [[nodiscard]] std::string label() const;  ///< "splash: h 32.5 mm, B 2e+04 Pa, ..."
};

/// The last few hundred frames of the panel's plots, and the settings tried this session.
class PanelHistory {
public:
    static constexpr std::size_t kLength = 300;
    static constexpr std::size_t kMaxTried = 24;
    /// Adds a simulated frame (republished frames, steps == 0, are ignored). `frameSeconds` turns the
    /// frame's solver time into ms per simulated second.
    void push(const Snapshot& s, const std::string& scene = "", double frameSeconds = 1.0 / 60.0);
    /// Forgets the plots and the energy reference (a reset); the tried settings stay.
    void clear();
    /// Average compression, 100 max(rho / rho0 - 1, 0), per frame (FrameStats::compressionAvgPct).
    [[nodiscard]] const std::vector<float>& compressionPct() const { return compression_; }
    [[nodiscard]] const std::vector<float>& msPerStep() const { return msPerStep_; }
    [[nodiscard]] const std::vector<TriedSetting>& tried() const { return tried_; }
    [[nodiscard]] int current() const { return current_; }  ///< index into tried(), -1 before the first frame
    /// Total energy change since the current setting started, % of its energy then per simulated second.
    [[nodiscard]] std::optional<double> energyDriftPctPerS() const;
    [[nodiscard]] double msPerSimSecond() const { return msPerSimS_; }
    /// The solver's wall ms per simulated frame, smoothed over about ten frames (one frame's figure
    /// jumps with what else ran on the cores meanwhile); 0 before the first frame.
    [[nodiscard]] double solverMsPerFrame() const { return solverMsPerFrame_; }

private:
    std::vector<float> compression_, msPerStep_;
    std::vector<TriedSetting> tried_;
    int current_ = -1;
    double energy0_ = 0.0, time0_ = 0.0, energy_ = 0.0, time_ = 0.0;
    bool haveEnergy0_ = false;
    double msPerSimS_ = 0.0;
    double solverMsPerFrame_ = 0.0;
};

/// What a parameter set costs before it runs: the step the limits allow, the steps a frame needs for it
/// and the panel's line for it, "B = 1e+06 Pa needs dt <= 0.0971 ms: 172 steps per frame".
struct SettingCost {
    float dt = 0.0f;  ///< s
    int stepsPerFrame = 0;
    std::string text;
};
[[nodiscard]] SettingCost costOfSetting(const SolverParams& p, const std::vector<Effect>& effects, double frameSeconds);

/// Which pressure solver to show a class for a scene, from the two this session has measured on it
/// (WCSPH and DFSPH; "" until both ran): "for a live demo pick DFSPH: 14x less time per simulated
/// second, compression 0.1 % vs 2.3 %".
[[nodiscard]] std::string liveDemoAdvice(const PanelHistory& h, const std::string& scene);

/// Which of the two holds the window back: the solver's wall ms per simulated frame against the frame's
/// real-time budget (frameSeconds), and the drawing's ms per drawn frame against 30 fps. The panel's
/// line under the frame rate: "solver 9.8 of 16.7 ms a frame, drawing 31.0 ms: the drawing holds the
/// frame rate". drawMs 0: not measured yet ("solver ... ms a frame" only).
[[nodiscard]] std::string frameBudget(double solverMsPerFrame, double frameSeconds, double drawMs);

/// Lowers dt to the stability limits of the other parameters. Returns the notice ("" if unchanged).
[[nodiscard]] std::string keepDtStable(SolverParams& p, const std::vector<Effect>& effects);
/// WCSPH: raises B to the listed effects' stiffness floor (wcsphStiffnessFloor: surface tension's
/// cohesion collapses a softer fluid and the step shrinks without end). Returns the notice ("" if
/// unchanged, and always for DFSPH and PBF).
[[nodiscard]] std::string keepStiffnessAboveEffects(SolverParams& p, const std::vector<Effect>& effects);
/// Keeps h's kernel support within kMinSupportSpacings .. kMaxSupportSpacings of `spacing` (a kernel
/// switch to Mueller's, whose support is h, not 2h, would otherwise leave a particle without neighbours).
/// Returns the notice ("" if unchanged).
[[nodiscard]] std::string keepSupportValid(SolverParams& p, float spacing);

}  // namespace sph::app
