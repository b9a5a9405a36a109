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

/// Whether one of the scene's notes says `text` (a note that states a number its test checks).
inline bool notesSay(const Scene& scene, const std::string& text) {
    for (const std::string& n : scene.notes)
        if (n.find(text) != std::string::npos) return true;
    return false;
}

// Two blobs that collide head-on (with a net drift, so the total is not trivially zero) in a box far
// larger than their motion: pressure (with negative pressure kept: both signs of force) and viscosity.
inline const char* kCollision = R"(
effects = ["pressure", "viscosity"]
[domain]
min = [-1.0, -1.0, -1.0]
max = [1.0, 1.0, 1.0]
[particles]
spacing = 0.02
[[fluid]]
min = [-0.22, -0.1, -0.1]
max = [-0.02, 0.1, 0.1]
velocity = [0.6, 0.0, 0.02]
[[fluid]]
min = [0.02, -0.05, -0.08]
max = [0.22, 0.15, 0.12]
velocity = [-0.3, 0.1, 0.0]
[solver]
h = 0.026
B = 2000.0
mu = 0.5
dt = 0.001
clamp_negative_pressure = false
gravity = [0.0, 0.0, 0.0]
)";

}  // namespace sph::test
