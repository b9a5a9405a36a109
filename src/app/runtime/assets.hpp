#pragma once
// Where the shipped assets live, and how a SCENE argument (a name or a path) becomes a file.

#include <filesystem>
#include <string>
#include <vector>

namespace sph::app {

/// The demo's default scene (assets/scenes/<name>.toml).
inline constexpr const char* kDefaultScene = "splash";

/// assets/ of this build: $SPHDEMO_ASSETS if set, else the source tree's assets/ the build was made from.
[[nodiscard]] std::filesystem::path assetDir();
/// Names of the shipped scenes (file stems in assets/scenes), sorted.
[[nodiscard]] std::vector<std::string> shippedScenes();
/// A path that exists is used as is; otherwise a bare name is looked up as assets/scenes/<name>.toml.
/// Throws SceneError naming both places and the shipped scenes when neither exists.
[[nodiscard]] std::filesystem::path resolveScene(const std::string& arg);

}  // namespace sph::app
