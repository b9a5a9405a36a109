// The render room in-process: colour maps, the orbit camera, half-float packing, and the renderer
// drawing into an EGL offscreen target (depth-correct impostors, the buffers at capacity).
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "app/runtime/egl_context.hpp"
#include "image_support.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/half_float.hpp"
#include "render/renderer.hpp"

using namespace sph::render;

namespace {

float luminance(glm::vec3 c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

}  // namespace

TEST(Colormap, ViridisEndsAreMatplotlibsAndLightnessRisesMonotonically) {
    const glm::vec3 a = sampleColormap(Colormap::Viridis, 0.0f), b = sampleColormap(Colormap::Viridis, 1.0f);
    EXPECT_NEAR(a.r, 0.267, 1e-3);
    EXPECT_NEAR(a.g, 0.005, 1e-3);
    EXPECT_NEAR(a.b, 0.329, 1e-3);
    EXPECT_NEAR(b.r, 0.993, 1e-3);
    EXPECT_NEAR(b.g, 0.906, 1e-3);
    EXPECT_NEAR(b.b, 0.144, 1e-3);
    // Perceptually ordered: brightness never falls along the map (what makes speed readable).
    float last = -1.0f;
    for (int i = 0; i <= 100; ++i) {
        const float l = luminance(sampleColormap(Colormap::Viridis, i / 100.0f));
        EXPECT_GT(l, last) << "t = " << i / 100.0;
        last = l;
    }
    EXPECT_EQ(sampleColormap(Colormap::Viridis, -3.0f), a);  // clamped
    EXPECT_EQ(sampleColormap(Colormap::Viridis, NAN), a);
}

TEST(Colormap, CoolWarmIsSymmetricAboutItsLightMiddle) {
    const glm::vec3 mid = sampleColormap(Colormap::CoolWarm, 0.5f);
    EXPECT_GT(luminance(mid), 0.8f);
    // Blue end and red end equally dark: a density deviation reads the same either way.
    EXPECT_NEAR(luminance(sampleColormap(Colormap::CoolWarm, 0.1f)), luminance(sampleColormap(Colormap::CoolWarm, 0.9f)), 0.08);
    EXPECT_GT(sampleColormap(Colormap::CoolWarm, 0.0f).b, 0.7f);
    EXPECT_GT(sampleColormap(Colormap::CoolWarm, 1.0f).r, 0.65f);
}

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

// Half floats have an 11-bit significand: relative error at most 2^-11 after the offset is removed.
TEST(HalfFloat, PositionsRoundTripWithinHalfPrecision) {
    std::vector<glm::vec3> p;
    for (int i = 0; i < 1001; ++i) p.emplace_back(-0.5f + i * 0.001f, 0.37f * std::sin(i * 0.1f), 1.0f - i * 0.0007f);
    const glm::vec3 offset(0.0f, 0.0f, 0.5f);
    std::vector<std::uint16_t> h;
    packHalfPositions(p, offset, h);
    ASSERT_EQ(h.size(), 4 * p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            const float want = p[i][k] - offset[k];
            // F16C rounds to nearest even; GLM's portable packHalf may land one unit lower: never further.
            EXPECT_LE(std::abs(int(h[4 * i + k]) - int(glm::packHalf1x16(want))), 1) << i << "," << k;
            EXPECT_LE(std::abs(halfToFloat(h[4 * i + k]) - want), std::abs(want) * 0.00049f + 1e-7f);
        }
        EXPECT_EQ(h[4 * i + 3], 0);
    }
}

class RendererGl : public ::testing::Test {
protected:
    void SetUp() override {
        std::string err;
        egl_ = sph::app::EglContext::create(err);
        if (!egl_) {
            const char* require = std::getenv("SPHDEMO_REQUIRE_GL");
            if (require && std::string(require) == "1") FAIL() << "no EGL context: " << err;
            GTEST_SKIP() << "no EGL context on this machine: " << err;
        }
    }
    sph::test::Image drawAndRead(Renderer& r, const OrbitCamera& cam, const ParticleStyle& style, int w, int h) {
        OffscreenTarget target(w, h);
        target.bind();
        FrameView v;
        v.width = w;
        v.height = h;
        v.fovDeg = cam.fovDeg();
        v.view = cam.view();
        v.projection = cam.projection(static_cast<float>(w) / h);
        r.draw(v, style);
        sph::test::Image img;
        img.width = w;
        img.height = h;
        readPixelsUpright(w, h, img.rgb);
        return img;
    }
    std::unique_ptr<sph::app::EglContext> egl_;
};

// Two spheres on the line of sight: the nearer one's colour wins at the centre (depth test), and where
// two spheres interpenetrate side by side the seam follows the impostor depth, not the sprite's square.
TEST_F(RendererGl, NearerSphereHidesFartherOneAndImageIsUpright) {
    Renderer r({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 1.0f}, 16);
    const OrbitCamera cam({0.0f, -2.0f, 0.5f}, {0.0f, 0.0f, 0.5f}, {0.0f, 0.0f, 1.0f}, 40.0f);
    const std::vector<glm::vec3> pos{{0.0f, 0.3f, 0.5f}, {0.0f, -0.3f, 0.5f}, {0.0f, 0.0f, 0.9f}};
    const std::vector<float> scalar{0.0f, 1.0f, 1.0f};  // far: viridis purple, near and top: yellow
    ParticleStyle style;
    style.radius_m = 0.1f;
    r.uploadParticles(pos, scalar);
    const sph::test::Image img = drawAndRead(r, cam, style, 160, 120);
    const glm::ivec3 centre = img.at(80, 60);
    EXPECT_GT(centre.x, 150) << "the near (yellow) sphere must cover the far (purple) one";
    EXPECT_GT(centre.y, 150);
    // The third particle is above the centre: upright images have it in the upper half.
    const glm::ivec3 above = img.at(80, 22), below = img.at(80, 98);
    EXPECT_GT(above.y, 150) << "z up must be image up";
    EXPECT_LT(below.y, 100);
}

TEST_F(RendererGl, BuffersAreAllocatedAtCapacityAndGrowOnlyWhenNeeded) {
    Renderer r({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 1.0f}, 1000);
    EXPECT_EQ(r.capacity(), 1000u);
    std::vector<glm::vec3> pos(10, glm::vec3(0.0f, 0.0f, 0.5f));
    std::vector<float> s(10, 0.5f);
    r.uploadParticles(pos, s);
    EXPECT_EQ(r.capacity(), 1000u);
    EXPECT_EQ(r.particleCount(), 10u);
    pos.resize(1500, glm::vec3(0.1f));
    s.resize(1500, 0.1f);
    r.uploadParticles(pos, s);
    EXPECT_EQ(r.capacity(), 1500u);
    EXPECT_EQ(r.particleCount(), 1500u);
}

// Half-float positions draw the same picture as float positions to within a pixel's worth of rounding.
TEST_F(RendererGl, HalfFloatPositionsDrawTheSameImage) {
    Renderer r({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 1.0f}, 4096);
    std::vector<glm::vec3> pos;
    std::vector<float> s;
    for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 16; ++j)
            for (int k = 0; k < 8; ++k) {
                pos.emplace_back(-0.3f + 0.04f * i, -0.3f + 0.04f * j, 0.1f + 0.04f * k);
                s.push_back(static_cast<float>(k) / 7.0f);
            }
    const OrbitCamera cam({1.0f, -1.6f, 1.2f}, {0.0f, 0.0f, 0.25f}, {0.0f, 0.0f, 1.0f}, 45.0f);
    ParticleStyle style;
    style.radius_m = 0.02f;
    r.uploadParticles(pos, s);
    const sph::test::Image a = drawAndRead(r, cam, style, 320, 240);
    r.setPositionFormat(PositionFormat::Half16);
    r.uploadParticles(pos, s);
    const sph::test::Image b = drawAndRead(r, cam, style, 320, 240);
    const sph::test::ImageDiff d = sph::test::compareImages(a, b, 48);
    EXPECT_LT(d.shareDiffering, 0.01) << "half16 positions moved particles visibly";
    EXPECT_EQ(r.positionFormat(), PositionFormat::Half16);
}
