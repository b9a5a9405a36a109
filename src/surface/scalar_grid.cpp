#include "surface/scalar_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sph::surface {

void ScalarGrid::reset(glm::vec3 lo, glm::vec3 hi, float s) {
    origin = lo;
    step = s;
    for (int a = 0; a < 3; ++a) dims[a] = std::max(2, static_cast<int>(std::ceil((hi[a] - lo[a]) / s)) + 1);
    values.assign(static_cast<std::size_t>(dims.x) * dims.y * dims.z, 0.0f);
    for (int a = 0; a < 3; ++a) bricks[a] = (dims[a] - 1 + kBrick - 1) / kBrick;
    active.assign(static_cast<std::size_t>(bricks.x) * bricks.y * bricks.z, 0);
}

std::size_t ScalarGrid::activeBrickCount() const {
    return static_cast<std::size_t>(std::count(active.begin(), active.end(), std::uint8_t{1}));
}

}  // namespace sph::surface
