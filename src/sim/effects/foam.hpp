#pragma once
// Spray, foam and bubbles: diffuse particles after Ihmsen, Akinci, Akinci & Teschner 2012 ("Unified
// spray, foam and bubbles for particle-based fluids"), one-way: they read the fluid and never act on it.
// A scene lists "foam" in its effects; its parameters are the [foam] table (foam.cpp declares them).
//
// Each step, for each fluid particle i (support H, W~(r) = 1 - r/H):
//   trapped air   v_diff = sum_j |v_ij| (1 - v^_ij . x^_ij) W~_ij      (fluid meeting fluid: impacts)
//   wave crest    kappa  = sum_j (1 - n^_i . n^_j) W~_ij over j behind i's surface normal, where i
//                 moves along its normal (v^_i . n^_i >= 0.6) and it is near the surface
//   kinetic       E = |v_i|^2 / 2 (J/kg)
// each clamped to [min, max] and scaled to [0, 1] (Phi), and i emits I_k (k_ta I_ta + k_wc I_wc) dt
// diffuse particles on average, in a cylinder around it along its velocity. A diffuse particle's kind
// is set by its fluid neighbours each step: fewer than 6, spray (ballistic); 6 to 20, foam (carried
// by the fluid's averaged velocity, ageing: it dies when its lifetime is out); more than 20, bubble
// (buoyancy against gravity and drag toward the fluid's velocity). A budget caps the count.
// Deterministic: the random numbers are a hash of the emitting particle's id and the step, the
// emission runs in the fluid's sorted order, so the same run gives the same diffuse particles for any
// thread count.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "sim/effects/effect.hpp"

namespace sph {

class SpatialHash;
class Neighborhood;

enum class DiffuseKind : std::uint8_t { Spray = 0, Foam = 1, Bubble = 2 };

/// The foam effect's parameters ([foam] in a scene), resolved.
struct FoamParams {
    std::size_t maxCount = 10000;
    float trappedAir = 200.0f;    ///< k_ta: diffuse particles per second at full trapped-air and kinetic potential
    float waveCrest = 200.0f;     ///< k_wc: the same for the wave-crest potential
    float lifetime = 3.0f;        ///< s, a foam particle's life on the surface
    float trappedMin = 1.0f, trappedMax = 6.0f;   ///< v_diff's range, m/s
    float crestMin = 0.3f, crestMax = 2.0f;       ///< kappa's range
    float kineticMin = 1.0f, kineticMax = 8.0f;   ///< E's range, J/kg
    float buoyancy = 2.0f;        ///< k_b: a bubble's buoyancy in units of g
    float drag = 0.8f;            ///< k_d: the share of the fluid's velocity a bubble takes each step
};
[[nodiscard]] FoamParams foamParams(const SolverParams& p);

/// What the diffuse particles see of the fluid, in the solver's sorted order.
struct FluidView {
    const SpatialHash* grid = nullptr;      ///< sorted positions (grid->sortedX() ...)
    const Neighborhood* neighbours = nullptr; ///< each fluid particle's neighbours within `support`, if known (else the grid is asked)
    const glm::vec3* velocity = nullptr;    ///< sorted, m/s
    const std::uint32_t* id = nullptr;      ///< sorted
    std::size_t count = 0;
    float support = 0.1f;                   ///< H, m (at most the grid's cell)
    float spacing = 0.02f;
    glm::vec3 gravity{0.0f, 0.0f, -9.81f};
    glm::vec3 domainMin{0.0f}, domainMax{1.0f};
};

class FoamSystem {
public:
    /// One step: emission from the fluid, then each diffuse particle's kind, motion and age.
    void step(const FluidView& f, const FoamParams& p, float dt);
    void clear();
    /// Adds a diffuse particle (tests; the emission's own way in).
    void add(glm::vec3 x, glm::vec3 v, float life);

    [[nodiscard]] std::size_t size() const { return x_.size(); }
    [[nodiscard]] const std::vector<glm::vec3>& positions() const { return x_; }
    [[nodiscard]] const std::vector<glm::vec3>& velocities() const { return v_; }
    [[nodiscard]] const std::vector<DiffuseKind>& kinds() const { return kind_; }
    [[nodiscard]] const std::vector<float>& lifetimes() const { return life_; }
    [[nodiscard]] std::size_t count(DiffuseKind k) const;
    [[nodiscard]] std::uint64_t emitted() const { return emitted_; }

private:
    void emit(const FluidView& f, const FoamParams& p, float dt);
    void advect(const FluidView& f, const FoamParams& p, float dt);
    std::vector<glm::vec3> x_, v_;
    std::vector<float> life_;
    std::vector<DiffuseKind> kind_;
    std::vector<glm::vec3> normal_;  // per fluid particle, scratch
    std::vector<float> rate_;        // per fluid particle: expected emissions this step
    std::uint64_t step_ = 0, emitted_ = 0;
};

/// The foam effect's pass (the solver runs it after each good step): its diffuse particles.
class FoamEffect final : public StepObserver {
public:
    void afterStep(const stages::Context& c, float dt) override;
    void clear() override { system_.clear(); }
    [[nodiscard]] const FoamSystem& system() const { return system_; }

private:
    FoamSystem system_;
};

}  // namespace sph
