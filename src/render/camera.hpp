#pragma once
// An orbit camera: the viewer circles a target point. Orbit, pan and zoom move it the way the mouse
// says; view and projection matrices come out for the renderer. Plain GLM maths, no GL.

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace sph::render {

class OrbitCamera {
public:
    /// Starts at `eye` looking at `target`, `up` the world's up (the scenes' z), vertical field of view in degrees.
    OrbitCamera(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float fovDeg);
    OrbitCamera() : OrbitCamera({1.0f, 2.0f, 1.5f}, {0.0f, 0.0f, 0.25f}, {0.0f, 0.0f, 1.0f}, 45.0f) {}

    /// Mouse drag by (dx, dy) pixels: turns about the target (yaw about up, pitch kept short of the poles).
    void orbit(float dxPixels, float dyPixels);
    /// Mouse drag by (dx, dy) pixels: moves eye and target together so the point under the cursor follows it.
    void pan(float dxPixels, float dyPixels, float viewportHeightPixels);
    /// Wheel clicks: > 0 moves closer (10 % of the distance per click).
    void zoom(float clicks);

    [[nodiscard]] glm::vec3 eye() const;
    [[nodiscard]] glm::vec3 target() const { return target_; }
    [[nodiscard]] float distance() const { return distance_; }
    [[nodiscard]] float fovDeg() const { return fovDeg_; }
    [[nodiscard]] glm::mat4 view() const;
    /// Perspective with near/far planes scaled to the distance (depth precision follows the zoom).
    [[nodiscard]] glm::mat4 projection(float aspect) const;

private:
    glm::vec3 target_;
    glm::vec3 e1_, e2_, e3_;  // world basis with e3 = up
    float distance_ = 1.0f;
    float yaw_ = 0.0f;    // radians about e3, from e1
    float pitch_ = 0.0f;  // radians above the e1-e2 plane
    float fovDeg_ = 45.0f;
};

}  // namespace sph::render
