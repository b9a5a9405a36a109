#pragma once
// The physical and numerical parameters of a simulation, in SI units, with the lecture's defaults.

#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "sim/kernels.hpp"

namespace sph {

/// Equation of state.
enum class Eos {
    Tait,      ///< Cole/Tait: p = B ((rho/rho0)^gamma - 1)  (Monaghan 1994, "Simulating free surface flows with SPH")
    IdealGas,  ///< p = k (rho - rho0) with k = B / rho0, the lecture's "ideal gas" form
};

/// How the domain walls act on the fluid.
enum class BoundaryMethod {
    Clamp,      ///< the lecture's: positions clamped into the box, normal velocity reflected with restitution
    Particles,  ///< Akinci et al. 2012, "Versatile rigid-fluid coupling for incompressible SPH": wall samples
};

/// How the neighbours are held each step (solver.neighbor_form; see neighbors/neighborhood.hpp). The
/// results differ only by float rounding (the sums run in another order); the speed differs a lot.
enum class NeighborChoice {
    Auto,    ///< lists below kListNeighborLimit lattice neighbours, ranges above (measured: docs/performance.md)
    Lists,   ///< exact neighbour lists
    Ranges,  ///< candidate ranges of the cell grid, tested in every pass
};

/// The pressure solver (solver.method): how incompressibility is bought. See stages/pressure_solver.hpp.
enum class PressureMethod {
    Wcsph,  ///< weakly compressible: the Tait/Cole EOS, a short acoustic step (the lecture's)
    Dfsph,  ///< divergence-free SPH (Bender & Koschier 2015, 2017): two velocity solves, a long CFL step
    Pbf,    ///< position-based fluids (Macklin & Mueller 2013): density constraints on positions
};

/// DFSPH's knobs (scene table [dfsph]).
struct DfsphParams {
    float tolerancePct = 0.1f;            ///< the density solve stops at this average compression, %
    float divergenceTolerancePct = 0.1f;  ///< the divergence solve stops at this average dt Drho/Dt / rho0, %
    int maxIterations = 100;              ///< per solve and step; a step that hits it is counted (cap hits)
    bool warmStart = true;                ///< start each solve from half the previous step's pressure
    float cfl = 0.4f;                     ///< lambda: a step moves no particle further than lambda spacings
    float maxDt = 0.005f;                 ///< longest step, s
    bool operator==(const DfsphParams&) const = default;
};

/// PBF's knobs (scene table [pbf]).
struct PbfParams {
    int iterations = 4;          ///< constraint projections per step; with tolerancePct > 0 the cap
    float tolerancePct = 0.0f;   ///< iterate until the average compression is below this, % (0: always `iterations`)
    bool warmStart = false;      ///< start from the last step's multipliers where a particle is compressed (pbf.cpp)
    float epsilon = 0.01f;       ///< relaxation, as a fraction of the constraint's gradient norm at rest
    float scorrK = 0.0f;         ///< tensile correction strength k (0: off; see pressure_pbf.cpp)
    float scorrN = 4.0f;         ///< its exponent n
    float scorrDq = 0.2f;        ///< its reference distance, as a fraction of the kernel support
    float xsph = 0.01f;          ///< XSPH velocity smoothing c
    float cfl = 0.8f;            ///< lambda: a step moves no particle further than lambda spacings
    float maxDt = 1.0f / 60.0f;  ///< longest step, s (a 60 fps frame: one step per frame when slow)
    bool operator==(const PbfParams&) const = default;
};

[[nodiscard]] std::string_view methodName(PressureMethod m);  ///< "wcsph", "dfsph", "pbf"
[[nodiscard]] std::string_view eosName(Eos e);
[[nodiscard]] std::string_view neighborChoiceName(NeighborChoice c);
[[nodiscard]] std::string_view boundaryName(BoundaryMethod b);

/// An axis-aligned box, metres.
struct Box {
    glm::vec3 min{-0.5f, -0.5f, 0.0f};
    glm::vec3 max{0.5f, 0.5f, 1.0f};
    [[nodiscard]] bool contains(glm::vec3 p) const {
        return p.x >= min.x && p.y >= min.y && p.z >= min.z && p.x <= max.x && p.y <= max.y && p.z <= max.z;
    }
};

/// Parameters of registered effects that have no named field in SolverParams, by slot
/// (effects/effect.hpp, ParamSpec::slot). A slot never set holds its parameter's default: two sets that
/// differ only in slots left at their defaults compare equal.
class EffectValues {
public:
    /// The value in `slot`, or `def` if it was never set.
    [[nodiscard]] float get(int slot, float def) const {
        return slot >= 0 && static_cast<std::size_t>(slot) < set_.size() && set_[static_cast<std::size_t>(slot)] ? values_[static_cast<std::size_t>(slot)] : def;
    }
    void set(int slot, float v);
    /// Forgets a value (back to its parameter's default).
    void reset(int slot);
    bool operator==(const EffectValues& o) const;

private:
    std::vector<float> values_;
    std::vector<bool> set_;
};

struct SolverParams {
    float h = 0.055f;        ///< smoothing length, m
    float B = 3.0f;          ///< EOS stiffness, Pa
    float gamma = 7.0f;      ///< Tait exponent (dimensionless)
    float rho0 = 1000.0f;    ///< rest density, kg/m^3
    float mu = 3.5f;         ///< dynamic viscosity, Pa s
    float dt = 0.001f;       ///< largest time step, s (a frame is split into equal steps no larger)
    KernelKind kernel = KernelKind::CubicSpline;
    Eos eos = Eos::Tait;
    bool clampNegativePressure = true;  ///< p = max(p, 0): the usual remedy for tensile clumping
    glm::vec3 gravity{0.0f, 0.0f, -9.81f};  ///< m/s^2
    BoundaryMethod boundary = BoundaryMethod::Clamp;
    float restitution = 0.0f;  ///< fraction of normal speed kept when a particle is clamped at a wall
    int boundaryLayers = 0;    ///< sheets of wall particles (boundary = particles); 0 = enough to cover the support
    float spacing = 0.018f;    ///< initial particle spacing, m (sets the mass and the wall sampling)
    bool adaptiveDt = true;    ///< dt = min(dt, CFL, viscous, force limits) each step (see Solver::advance)
    float cfl = 0.25f;         ///< lambda of the adaptive CFL limit lambda h / (c + v_max)
    int maxRetries = 12;       ///< the blow-up guard's halvings in a row before it gives up (0: stop at the first bad step)
    NeighborChoice neighborForm = NeighborChoice::Auto;
    PressureMethod method = PressureMethod::Wcsph;
    DfsphParams dfsph;
    PbfParams pbf;
    EffectValues effectValues;  ///< the registered effects' parameters without a field here
    /// WCSPH's step is dt (fixed, or the cap of the adaptive limits); DFSPH and PBF always take their
    /// own CFL step, at most their maxDt.
    [[nodiscard]] bool incompressible() const { return method != PressureMethod::Wcsph; }
    bool operator==(const SolverParams&) const = default;
};

/// Speed of sound of the EOS, m/s: c = sqrt(dp/drho at rho0) = sqrt(gamma B / rho0) for Tait.
[[nodiscard]] float soundSpeed(const SolverParams& p);

}  // namespace sph

namespace sph {

/// The EOS stops stiffening at a compression cap: p(rho) = p(cap rho0) above it. The cap is 1.5 rho0,
/// or, for a fluid so soft that its own weight compresses it more (the lecture's B = 3 Pa: about 3 rho0
/// at the bottom of its column), the density whose pressure is twice the deepest hydrostatic pressure
/// the box can hold, 2 rho0 |g| H. Flows that stay weakly compressible never reach it; an over-packed
/// start (a cluster squeezed to a tenth of its spacing) would otherwise release p = B (1000^7 - 1) at
/// once. Above the cap the fluid's stored energy per unit mass is bounded (see eosCapEnergy).
inline constexpr float kMaxEosCompression = 1.5f;
[[nodiscard]] float eosPressure(const SolverParams& p, float densityRatio);  ///< Pa, no cap, no clamp
[[nodiscard]] float eosDensityRatio(const SolverParams& p, float pressure);  ///< its inverse, rho / rho0
/// Internal energy per unit mass the EOS stores at density ratio x = rho / rho0, int_rho0^rho p / rho^2,
/// capped at capRatio and with negative pressure clamped as the solver's EOS is, J/kg (closed form).
[[nodiscard]] double eosInternalEnergy(const SolverParams& p, double x, double capRatio);
/// The cap as a density ratio for a domain of height `heightM`.
[[nodiscard]] float eosCapRatio(const SolverParams& p, float heightM);
/// int_rho0^inf p_capped(rho) / rho^2 drho, J/kg: the most energy per unit mass compression can store.
[[nodiscard]] double eosCapEnergy(const SolverParams& p, float heightM);

}  // namespace sph
