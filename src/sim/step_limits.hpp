#pragma once
// The time-step limits a parameter set implies (Monaghan 1992; Morris et al. 1997, "Modeling low
// Reynolds number incompressible flows using SPH"): the acoustic CFL limit dt <= lambda h / c and each
// running effect's own (the explicit viscosity's dt <= 0.125 h^2 / nu). The panel's slider ranges and
// prices, the scene's warnings and --check come from these; the solver's adaptive step takes the same
// effect limits (step_control.cpp).

#include <limits>
#include <vector>

#include "sim/effects/effect.hpp"
#include "sim/solver_params.hpp"

namespace sph {

inline constexpr float kCflNumber = 0.4f;  ///< lambda of the panel's stability limit (fixed dt)

struct DtLimits {
    float cfl = std::numeric_limits<float>::infinity();  ///< lambda h / c, s (infinity without pressure)
    struct Bound {
        Effect effect;
        const StepLimitSpec* spec;
        float dt;  ///< s
    };
    std::vector<Bound> effects;  ///< the running effects' limits, registry order
    [[nodiscard]] float tightest() const;
    /// The effect limit that binds (the tightest, and tighter than the acoustic one), or nullptr.
    [[nodiscard]] const Bound* bindingEffect() const;
};
/// The limits of the effects in `effects` (a scene's list): the acoustic one when pressure is among
/// them (only the stages that run limit dt), then each effect's own.
[[nodiscard]] DtLimits dtLimits(const SolverParams& p, const std::vector<Effect>& effects, float lambda = kCflNumber);

}  // namespace sph
