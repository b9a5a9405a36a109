#pragma once
// What the player does to the fluid while it runs: push or pull it with the mouse, tilt the tank and
// shake it (or let the scene shake it, [motion]).
//
// The tank's motion is simulated in the tank's frame: for a rigid tank translated by d(t), the fluid
// in it feels gravity and the inertial force -d''(t), and nothing else changes (walls, obstacles and
// the neighbour grid stay where they are); this is exact for translation. The view draws the tank at
// its lab position d(t). Tilting turns gravity in the tank's frame (slowly enough that the rotation's
// own inertial forces are negligible).

#include <numbers>
#include <optional>

#include <glm/vec3.hpp>

namespace sph {

/// The mouse force: an acceleration toward or away from a ray (the cursor's), with a smooth falloff,
///   a_i = w(r) (S e_r - c (v_i . e_r) e_r),  w = (1 - (r/R)^2)^2 for r < R,
/// r the distance of particle i from the ray (only in front of its origin), e_r the unit vector
/// from the ray to the particle, S > 0 pushes, S < 0 pulls, and c = 2 sqrt(|S| / R) damps the motion
/// along e_r (critically, for a particle near the ray), so a pulled blob gathers instead of orbiting.
struct PointerForce {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0.0f, 0.0f, -1.0f};  ///< unit
    float radius_m = 0.15f;                  ///< R
    float strength = 40.0f;                  ///< S, m/s^2
};
/// The acceleration the pointer gives a particle at x moving with v.
[[nodiscard]] glm::vec3 pointerAcceleration(const PointerForce& p, glm::vec3 x, glm::vec3 v);
/// Fastest the pointer can make a particle, m/s: sqrt(2 |S| R), the fall through its potential well.
[[nodiscard]] float pointerSpeed(const PointerForce& p);

/// A periodic translation of the tank, d(t) = A sin(2 pi f t) along `axis` ([motion] in a scene).
struct TankMotion {
    float amplitude_m = 0.0f;
    float frequency_hz = 0.0f;
    glm::vec3 axis{1.0f, 0.0f, 0.0f};  ///< unit
    [[nodiscard]] bool active() const { return amplitude_m > 0.0f && frequency_hz > 0.0f; }
    [[nodiscard]] double omega() const { return 2.0 * std::numbers::pi * frequency_hz; }
    [[nodiscard]] glm::vec3 displacement(double t) const;
    [[nodiscard]] glm::vec3 acceleration(double t) const;
    [[nodiscard]] float peakSpeed() const { return static_cast<float>(amplitude_m * omega()); }
};

/// The player's shake: one period of d(t) = A (1 - cos(2 pi f (t - t0))) / 2 along `axis`, starting
/// and ending at rest.
struct Shake {
    double start_s = 0.0;
    float amplitude_m = 0.04f;
    float frequency_hz = 2.0f;
    glm::vec3 axis{1.0f, 0.0f, 0.0f};
    [[nodiscard]] bool over(double t) const { return t >= start_s + 1.0 / frequency_hz; }
    [[nodiscard]] glm::vec3 displacement(double t) const;
    [[nodiscard]] glm::vec3 acceleration(double t) const;
    [[nodiscard]] float peakSpeed() const { return static_cast<float>(0.5 * amplitude_m * 2.0 * std::numbers::pi * frequency_hz); }
};

/// Gravity of magnitude |g| tilted by `tiltX_deg` about x and `tiltY_deg` about y (the panel's and the
/// arrow keys' tilt of the tank).
[[nodiscard]] glm::vec3 tiltedGravity(float magnitude, float tiltX_deg, float tiltY_deg);

}  // namespace sph
