#pragma once
// One simulated frame as the drawing side sees it: a copy of the particle positions, the chosen colour
// scalar and its range, and the frame's measurements. The solver thread fills one while the render
// thread draws another (see SimRunner), so drawing never waits for a step.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "render/colormap.hpp"
#include "sim/effects.hpp"
#include "sim/frame_stats.hpp"
#include "sim/solver.hpp"

namespace sph::app {

/// What the particles' colour shows.
enum class ColorQuantity { Water, Speed, Density, Pressure };
inline constexpr std::array<ColorQuantity, 4> kAllColorQuantities{ColorQuantity::Water, ColorQuantity::Speed,
                                                                  ColorQuantity::Density, ColorQuantity::Pressure};
[[nodiscard]] std::string_view colorQuantityName(ColorQuantity q);   ///< "water", "speed", ...
[[nodiscard]] std::string_view colorQuantityUnit(ColorQuantity q);   ///< "m/s", "kg/m^3", "Pa", ""
[[nodiscard]] std::optional<ColorQuantity> colorQuantityFromName(std::string_view name);
/// Speed and pressure use viridis; density uses the diverging map centred on rho0.
[[nodiscard]] render::Colormap colormapFor(ColorQuantity q);

struct Snapshot {
    std::uint64_t generation = 0;  ///< bumps at every reset or scene change
    int frame = 0;                 ///< simulated frames since the (re)start; frame 0 = initial state
    double time_s = 0.0;
    std::vector<glm::vec3> positions;  ///< m
    std::vector<float> scalar;         ///< the colour quantity per particle (empty for water)
    ColorQuantity quantity = ColorQuantity::Speed;
    float rangeMin = 0.0f, rangeMax = 1.0f;  ///< the legend's ends: the data's range (density: rho0 -+ max deviation)
    FrameStats stats;
    std::vector<Stage> stages;
    std::array<double, kStageCount> stageMsPerStep{};
    double msPerStep = 0.0;
    int steps = 0;                 ///< steps in this frame
    std::uint64_t clamps = 0;
    SolverParams params;
    std::vector<Effect> effects;
};

/// Copies what the drawing side needs from `solver` into `out` (reusing its buffers). `steps` is the
/// number of steps of the frame just simulated (timers cover exactly those).
void fillSnapshot(const Solver& solver, ColorQuantity q, int frame, int steps, std::uint64_t generation, Snapshot& out);

}  // namespace sph::app
