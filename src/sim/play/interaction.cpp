#include "sim/play/interaction.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace sph {

glm::vec3 pointerAcceleration(const PointerForce& p, glm::vec3 x, glm::vec3 v) {
    const glm::vec3 d = x - p.origin;
    const float along = glm::dot(d, p.direction);
    if (along <= 0.0f) return glm::vec3(0.0f);
    const glm::vec3 perp = d - along * p.direction;
    const float r2 = glm::dot(perp, perp), R2 = p.radius_m * p.radius_m;
    if (r2 >= R2) return glm::vec3(0.0f);
    const float r = std::sqrt(r2);
    const float q = 1.0f - r2 / R2, w = q * q;
    // on the ray itself the direction is undefined: push along a fixed perpendicular
    glm::vec3 er = r > 1e-6f * p.radius_m ? perp / r : glm::normalize(glm::cross(p.direction, std::abs(p.direction.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0)));
    const float c = 2.0f * std::sqrt(std::abs(p.strength) / p.radius_m);
    return w * (p.strength - c * glm::dot(v, er)) * er;
}

float pointerSpeed(const PointerForce& p) { return std::sqrt(2.0f * std::abs(p.strength) * p.radius_m); }

glm::vec3 TankMotion::displacement(double t) const {
    if (!active()) return glm::vec3(0.0f);
    return static_cast<float>(amplitude_m * std::sin(omega() * t)) * axis;
}

glm::vec3 TankMotion::acceleration(double t) const {
    if (!active()) return glm::vec3(0.0f);
    const double w = omega();
    return static_cast<float>(-amplitude_m * w * w * std::sin(w * t)) * axis;
}

glm::vec3 Shake::displacement(double t) const {
    if (t < start_s || over(t)) return glm::vec3(0.0f);
    const double w = 2.0 * std::numbers::pi * frequency_hz;
    return static_cast<float>(0.5 * amplitude_m * (1.0 - std::cos(w * (t - start_s)))) * axis;
}

glm::vec3 Shake::acceleration(double t) const {
    if (t < start_s || over(t)) return glm::vec3(0.0f);
    const double w = 2.0 * std::numbers::pi * frequency_hz;
    return static_cast<float>(0.5 * amplitude_m * w * w * std::cos(w * (t - start_s))) * axis;
}

glm::vec3 tiltedGravity(float magnitude, float tiltX_deg, float tiltY_deg) {
    const float ax = glm::radians(tiltX_deg), ay = glm::radians(tiltY_deg);
    // tilting the tank by +ay about y lets the water run toward +x: gravity gains a +x part
    return magnitude * glm::vec3(std::sin(ay) * std::cos(ax), -std::sin(ax), -std::cos(ax) * std::cos(ay));
}

}  // namespace sph
