// The orbit camera: its view looks at the target from the eye, and orbiting keeps the distance.
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "app/runtime/egl_context.hpp"
#include "support/image_support.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/half_float.hpp"
#include "render/renderer.hpp"

using namespace sph::render;

TEST(OrbitCamera, StartsAtTheSceneEyeAndKeepsDistanceWhileOrbiting) {
    const glm::vec3 eye(1.0f, 2.0f, 1.5f), target(0.0f, 0.0f, 0.25f);
    OrbitCamera cam(eye, target, {0.0f, 0.0f, 1.0f}, 45.0f);
    EXPECT_LT(glm::length(cam.eye() - eye), 1e-5f);
    const float d = cam.distance();
    cam.orbit(120.0f, -40.0f);
    EXPECT_NEAR(glm::length(cam.eye() - target), d, 1e-5f);
    // Dragging far up never flips the camera over the pole.
    cam.orbit(0.0f, 1e5f);
    EXPECT_LT(glm::dot(glm::normalize(cam.eye() - target), glm::vec3(0, 0, 1)), 1.0f);
    EXPECT_GT(cam.eye().z, target.z);
}

TEST(OrbitCamera, PanMovesEyeAndTargetTogetherAndZoomScalesDistance) {
    OrbitCamera cam({1.0f, 2.0f, 1.5f}, {0.0f, 0.0f, 0.25f}, {0.0f, 0.0f, 1.0f}, 45.0f);
    const glm::vec3 offset = cam.eye() - cam.target();
    cam.pan(50.0f, 20.0f, 720.0f);
    EXPECT_LT(glm::length((cam.eye() - cam.target()) - offset), 1e-5f);
    EXPECT_GT(glm::length(cam.target() - glm::vec3(0.0f, 0.0f, 0.25f)), 1e-3f);
    const float d = cam.distance();
    cam.zoom(1.0f);
    EXPECT_NEAR(cam.distance(), 0.9f * d, 1e-5f);
    cam.zoom(-1.0f);
    EXPECT_NEAR(cam.distance(), d, 1e-5f);
}
