#pragma once
// Effects and stages: a scene lists the physical effects it needs by name; they are resolved once,
// when the scene loads, into the ordered list of solver stages that run. A stage that is not in the
// list never runs and allocates nothing (see Solver).

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sph {

/// Physical effects a scene can ask for (`effects = [...]` in the scene file).
enum class Effect { Gravity, Pressure, Viscosity };
inline constexpr std::array<Effect, 3> kAllEffects{Effect::Gravity, Effect::Pressure, Effect::Viscosity};

/// Solver stages in the order a step runs them. `Neighbors` and `Density` exist only to serve the
/// effects that need them; `Integrate` and `Boundary` always run.
/// The scene elements' stages (appended: the effects' stages keep their numbers) run only while they
/// have work: `external` with a [motion], a shake or the mouse force, `solids` with [[obstacle]] or
/// [[body]], `sources` with [[emitter]] or [[drain]].
enum class Stage { Neighbors, Density, Pressure, Viscosity, Gravity, Integrate, Boundary, External, Solids, Sources };
inline constexpr std::size_t kStageCount = 10;
inline constexpr std::array<Stage, kStageCount> kAllStages{Stage::Neighbors, Stage::Density,   Stage::Pressure, Stage::Viscosity,
                                                        Stage::Gravity,   Stage::Integrate, Stage::Boundary, Stage::External,
                                                        Stage::Solids,    Stage::Sources};

[[nodiscard]] std::string_view effectName(Effect e);
[[nodiscard]] std::optional<Effect> effectFromName(std::string_view name);
/// "gravity, pressure, viscosity": for error messages.
[[nodiscard]] std::string knownEffectNames();

/// Stage name as it appears in stats.csv (`ms_<name>`) and in `--check`.
[[nodiscard]] std::string_view stageName(Stage s);

/// The stages a set of effects needs, in run order.
[[nodiscard]] std::vector<Stage> stagesFor(const std::vector<Effect>& effects);

/// The scene elements' and the player's stages that have work now.
struct PlayStages {
    bool external = false;  ///< a [motion], a shake or the mouse force
    bool solids = false;    ///< obstacles or bodies
    bool sources = false;   ///< emitters or drains
};
/// stagesFor(effects) with the play stages where a step runs them: external before integrate,
/// solids after it, sources last. The solver and --check both use it.
[[nodiscard]] std::vector<Stage> stagesFor(const std::vector<Effect>& effects, PlayStages play);

}  // namespace sph
