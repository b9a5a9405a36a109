#pragma once
// Scene files (TOML): the domain, the fluid blocks, the solver parameters, the camera and the list of
// effects to simulate. The format is documented in docs/scene-format.md and every shipped scene in
// assets/scenes/ is commented for students.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "sim/effects/effect.hpp"
#include "sim/solver.hpp"
#include "sim/solver_params.hpp"

namespace sph {

/// Bad scene input. The message names the file (or the --set option), the line or key and the
/// allowed values; the CLI prints it and exits with code 2.
/// The message is always one printable line: what it quotes of the input is escaped (oneLine).
class SceneError : public std::runtime_error {
public:
    explicit SceneError(const std::string& message);
};

/// A box of fluid filled with a cubic lattice at the scene's spacing so that its volume matches the
/// box's: along each axis the nearest whole number of layers (at least one), each particle standing
/// for a cube of one spacing, placed against the domain's wall where the box touches one (half a
/// spacing off it, where the walls' rest lattice continues) and centred in the box elsewhere; along an
/// axis where the box spans the domain wall to wall, as many layers as fit. The rest density stays
/// exact; `--check` prints how far each block's volume is from its box. (A packed block,
/// lattice_scale != 1, keeps whole layers from `min`: it is meant to be over-full.)
struct FluidBlock {
    glm::vec3 min{0.0f};
    glm::vec3 max{0.0f};
    glm::vec3 velocity{0.0f};  ///< initial velocity, m/s
    float latticeScale = 1.0f;  ///< lattice spacing / particles.spacing: < 1 packs the block (an over-compressed start)
    struct Lattice {
        glm::ivec3 counts{0};
        glm::vec3 origin{0.0f};  ///< the lattice's lower corner: point (i, j, k) is origin + spacing (i, j, k) + spacing / 2, m
    };
    /// The block's lattice at `spacing` (already times latticeScale) in `domain`.
    [[nodiscard]] Lattice lattice(float spacing, const Box& domain) const;
    /// Its counts alone.
    [[nodiscard]] glm::ivec3 counts(float spacing, const Box& domain) const { return lattice(spacing, domain).counts; }
};

/// Where the viewer starts (plain data; the renderer turns it into matrices).
struct Camera {
    glm::vec3 eye{1.0f, 2.0f, 1.5f};
    glm::vec3 target{0.0f, 0.0f, 0.25f};
    glm::vec3 up{0.0f, 0.0f, 1.0f};
    float fovDeg = 45.0f;
};

/// What to do with fluid particles that a block puts outside the domain (particles.outside).
enum class OutsidePolicy { Error, Drop, Clamp };

struct Scene {
    std::string name;
    std::string description;
    std::vector<std::string> notes;  ///< "try this" lines for the panel (at most kMaxNotes of kMaxNoteLength)
    std::filesystem::path file;
    Box domain;
    std::vector<FluidBlock> blocks;
    std::size_t maxParticles = 1'000'000;
    SolverParams params;
    Camera camera;
    std::vector<Effect> effects;
    OutsidePolicy outside = OutsidePolicy::Error;
    // play (docs/play.md): solids, sources and a moving tank
    std::vector<ObstacleSpec> obstacles;
    std::vector<BodySpec> bodies;
    std::vector<EmitterSpec> emitters;
    std::vector<DrainSpec> drains;
    TankMotion motion;

    /// The folder name built from `name` for out/<folder>: letters, digits, '-' and '_' kept, every
    /// other run of characters one '_', at most 64 characters, "scene" if nothing is left. A scene's
    /// name never chooses where files go ("../../x", "/etc", control characters: all stay in out/).
    [[nodiscard]] std::string folderName() const;
    /// Lattice points of the blocks (before dropping any outside the domain).
    [[nodiscard]] std::size_t particleCount() const;
    /// What the user should know before the run ("" if nothing): why setup() dropped or moved particles,
    /// and a fixed dt (solver.adaptive_dt = false) beyond the stability limits. The app prints it.
    [[nodiscard]] std::string setupWarning() const;
    /// The solver's initial state: every block's lattice, in block order.
    [[nodiscard]] SolverSetup setup() const;
    /// Human-readable resolved parameters and stages (what `sphdemo --check` prints).
    [[nodiscard]] std::string describe() const;
};

/// Hard ceiling for particles.max_count.
inline constexpr std::int64_t kParticleLimit = 5'000'000;
inline constexpr std::size_t kMaxNotes = 12;          ///< a scene's notes lines
inline constexpr std::size_t kMaxNoteLength = 240;

/// Loads and validates a scene file, then applies `overrides` ("KEY=VALUE", KEY a dotted scene key or
/// one of the lecture's aliases h, B, mu, dt, gamma, rho0, spacing, kernel, boundary), and validates
/// the result. Throws SceneError on any bad input.
[[nodiscard]] Scene loadScene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

/// The same from TOML text (tests); `label` stands for the file name in messages.
[[nodiscard]] Scene parseScene(std::string_view text, const std::string& label,
                               const std::vector<std::string>& overrides = {});

/// `text` on one printable line: control characters as \n, \t or \xNN (messages quote the user's input).
[[nodiscard]] std::string oneLine(std::string_view text);

/// "h -> solver.h, B -> solver.B, ..." for help texts.
[[nodiscard]] std::string aliasHelp();

}  // namespace sph
