#pragma once
// Scenes the play tests share.
#include <string>

#include "sim/scene/scene.hpp"

namespace sph::test {

// A tank at rest for the mouse force: 0.4 x 0.4 x 0.16 m of water at 2 cm spacing.
inline Scene restingTank(const std::string& extra = "") {
    return parseScene(R"(
effects = ["gravity", "pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.4]
[particles]
spacing = 0.02
max_count = 20000
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.16]
[solver]
method = "pbf"
h = 0.02
mu = 0.5
[boundary]
method = "particles"
)" + extra,
                      "tank.toml");
}

}  // namespace sph::test
