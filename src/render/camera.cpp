#include "render/camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace sph::render {

namespace {
constexpr float kMaxPitch = 1.5533f;  // 89 degrees: the view never flips over the pole
constexpr float kOrbitRadPerPixel = 0.006f;
}  // namespace

OrbitCamera::OrbitCamera(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float fovDeg)
    : target_(target), fovDeg_(std::clamp(fovDeg, 5.0f, 120.0f)) {
    e3_ = glm::length(up) > 0.0f ? glm::normalize(up) : glm::vec3(0.0f, 0.0f, 1.0f);
    const glm::vec3 helper = std::abs(e3_.x) < 0.9f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    e1_ = glm::normalize(helper - glm::dot(helper, e3_) * e3_);
    e2_ = glm::cross(e3_, e1_);
    const glm::vec3 d = eye - target;
    distance_ = std::max(glm::length(d), 1e-3f);
    const glm::vec3 u = d / distance_;
    pitch_ = std::clamp(std::asin(std::clamp(glm::dot(u, e3_), -1.0f, 1.0f)), -kMaxPitch, kMaxPitch);
    yaw_ = std::atan2(glm::dot(u, e2_), glm::dot(u, e1_));
}

glm::vec3 OrbitCamera::eye() const {
    const float cp = std::cos(pitch_);
    return target_ + distance_ * (cp * std::cos(yaw_) * e1_ + cp * std::sin(yaw_) * e2_ + std::sin(pitch_) * e3_);
}

void OrbitCamera::orbit(float dx, float dy) {
    yaw_ -= dx * kOrbitRadPerPixel;
    pitch_ = std::clamp(pitch_ + dy * kOrbitRadPerPixel, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::pan(float dx, float dy, float viewportHeight) {
    const glm::vec3 forward = glm::normalize(target_ - eye());
    const glm::vec3 right = glm::normalize(glm::cross(forward, e3_));
    const glm::vec3 up = glm::cross(right, forward);
    // metres per pixel at the target's depth
    const float scale = 2.0f * distance_ * std::tan(glm::radians(fovDeg_) * 0.5f) / std::max(viewportHeight, 1.0f);
    target_ += (-dx * right + dy * up) * scale;
}

void OrbitCamera::zoom(float clicks) { distance_ = std::clamp(distance_ * std::pow(0.9f, clicks), 0.02f, 100.0f); }

glm::mat4 OrbitCamera::view() const { return glm::lookAt(eye(), target_, e3_); }

glm::mat4 OrbitCamera::projection(float aspect) const {
    return glm::perspective(glm::radians(fovDeg_), std::max(aspect, 1e-3f), distance_ * 0.01f, distance_ * 50.0f);
}

}  // namespace sph::render
