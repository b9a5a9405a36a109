#pragma once
// Helpers shared by the physics tests.
#include <string>
#include <vector>

#include "sim/scene/scene.hpp"

namespace sph::test {

inline std::string scenePath(const std::string& name) { return std::string(SPHDEMO_ASSET_DIR) + "/scenes/" + name + ".toml"; }

inline Scene shippedScene(const std::string& name, const std::vector<std::string>& overrides = {}) {
    return loadScene(scenePath(name), overrides);
}

}  // namespace sph::test
