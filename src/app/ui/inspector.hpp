#pragma once
// The teaching views' content, apart from any drawing (docs/teach.md): the inspected particle's force
// terms as named, coloured arrows, the stage-by-stage walk through a step, the kernel view's samples
// and formulas, and picking a particle with a ray. The panel (ImGui) and the renderer draw these.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "app/runtime/frame_snapshot.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "sim/inspection.hpp"
#include "sim/kernels.hpp"

namespace sph::app {

/// One force term of the inspector, as the panel lists it and the 3D view draws it.
struct TermView {
    std::string_view name;   ///< "pressure", "walls", "viscosity", "gravity", "external", "sum"
    glm::vec3 value{0.0f};   ///< m/s^2
    glm::vec3 colour{1.0f};
};
/// The terms that the scene's stages computed (a stage that does not run has no row), then their sum.
[[nodiscard]] std::vector<TermView> termViews(const Inspection& in, const std::vector<Stage>& stages);

/// Arrow length per acceleration: 4 spacings for 9.81 m/s^2, at most 15 spacings (the direction kept).
[[nodiscard]] float arrowLength(float acceleration, float spacing_m);
/// Line segments of an arrow from `from` along `a` (shaft and a two-stroke head), empty for a ~0 vector.
[[nodiscard]] std::vector<glm::vec3> arrowSegments(glm::vec3 from, glm::vec3 a, float spacing_m);

/// The stage-by-stage walk through one step: the stages of the snapshot's list that act on a particle,
/// in the order the step runs them (neighbours, density, pressure, viscosity, gravity, external, integrate).
[[nodiscard]] std::vector<Stage> walkStages(const std::vector<Stage>& stages);
/// What stage `s` did to the inspected particle, one line ("density: 1003.2 kg/m^3, p = 55.1 Pa").
[[nodiscard]] std::string walkLine(Stage s, const Inspection& in);
/// Whether term `name` is shown after `shown` of the walk's stages (all with shown < 0).
[[nodiscard]] bool termRevealed(std::string_view name, const std::vector<Stage>& walk, int shown);

/// One more curve on the kernel view's r axis: an effect's own pair function (surface tension's
/// cohesion and adhesion splines), sampled at KernelPlot::r.
struct KernelCurve {
    std::string name, unit;
    std::vector<float> v;
};

/// The kernel view: W, dW/dr and the Laplacian of the kernel family at h, sampled on [0, support],
/// the formulas as text, and the inspected particle's neighbour distances to mark on the r axis; with
/// the listed effects' own splines (surface tension: Akinci's C(r) and A(r)) after them.
struct KernelPlot {
    std::string family;                          ///< "cubic spline", ...
    std::string wName, dwName, lapName;          ///< which kernel each plot is ("poly6 W (density)", ...)
    std::vector<std::string> formulas;           ///< one line each
    float support = 0.0f;                        ///< m
    std::vector<float> r, w, dw, lap;            ///< samples (1/m^3, 1/m^4, 1/m^5)
    std::vector<float> marks;                    ///< neighbour distances, m
    std::vector<KernelCurve> effectCurves;       ///< the listed effects' splines, in the registry's order
};
[[nodiscard]] KernelPlot kernelPlot(KernelKind kind, float h, int samples, const Inspection* in, const std::vector<Effect>& effects = {});

/// The fluid particle whose drawn sphere (radius_m) the ray meets first: its index in `positions`.
[[nodiscard]] std::optional<std::size_t> pickParticle(const Ray& ray, std::span<const glm::vec3> positions, float radius_m);

/// The inspector's rows as text (the panel's table): the state, then one row per term (termViews'
/// order), then the solver's own acceleration.
[[nodiscard]] std::vector<std::string> inspectorLines(const Inspection& in, const std::vector<Stage>& stages);
/// The compact form drawn into frames (--inspect): three state rows, then one row per term with its
/// magnitude (the arrows show the directions), the sum with the solver's own beside it.
[[nodiscard]] std::vector<std::string> overlayLines(const Inspection& in, const std::vector<Stage>& stages);
inline constexpr std::size_t kOverlayStateRows = 3;

}  // namespace sph::app
