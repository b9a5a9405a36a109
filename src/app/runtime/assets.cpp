#include "app/runtime/assets.hpp"

#include <algorithm>
#include <cstdlib>

#include "sim/scene/scene.hpp"

namespace sph::app {

std::filesystem::path assetDir() {
    if (const char* env = std::getenv("SPHDEMO_ASSETS"); env && *env) return env;
    return SPHDEMO_ASSET_DIR;
}

std::vector<std::string> shippedScenes() {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(assetDir() / "scenes", ec))
        if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::filesystem::path resolveScene(const std::string& arg) {
    std::error_code ec;
    const std::filesystem::path direct(arg);
    if (std::filesystem::is_regular_file(direct, ec)) return direct;
    const std::filesystem::path named = assetDir() / "scenes" / (arg + ".toml");
    if (direct.extension() != ".toml" && std::filesystem::is_regular_file(named, ec)) return named;
    std::string list;
    for (const auto& n : shippedScenes()) list += (list.empty() ? "" : ", ") + n;
    throw SceneError(arg + ": scene file not found (looked for " + direct.string() +
                     (direct.extension() != ".toml" ? " and " + named.string() : "") + "); shipped scenes: " + list);
}

}  // namespace sph::app
