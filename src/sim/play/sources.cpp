#include "sim/play/sources.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace sph {

std::vector<glm::vec3> nozzleDisc(const EmitterSpec& e, float spacing) {
    const glm::vec3 d = glm::normalize(e.direction);
    const glm::vec3 u = glm::normalize(glm::cross(d, std::abs(d.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0)));
    const glm::vec3 w = glm::cross(d, u);
    std::vector<glm::vec3> pts;
    const int n = static_cast<int>(std::ceil(e.radius / spacing));
    for (int j = -n; j <= n; ++j)
        for (int i = -n; i <= n; ++i) {
            // a lattice centred on the nozzle: half-spacing offsets keep an even count symmetric
            const float a = (static_cast<float>(i) + 0.5f) * spacing, b = (static_cast<float>(j) + 0.5f) * spacing;
            if (a * a + b * b <= e.radius * e.radius) pts.push_back(a * u + b * w);
        }
    if (pts.empty()) pts.push_back(glm::vec3(0.0f));  // a nozzle narrower than a spacing emits one particle
    return pts;
}

double emitInterval(const EmitterSpec& e, std::size_t discSize, float spacing) {
    const double full = spacing / std::max(e.speed, 1e-6f);
    return e.rate > 0.0f ? std::max(full, static_cast<double>(discSize) / e.rate) : full;
}

}  // namespace sph
