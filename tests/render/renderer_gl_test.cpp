// The renderer drawing into an EGL offscreen target: depth-correct impostors, an upright image, the
// buffers at capacity, half-float positions drawing the same image.
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include "support/gl_support.hpp"
#include "support/image_support.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/half_float.hpp"
#include "render/renderer.hpp"

using namespace sph::render;

namespace {

}  // namespace

// Two spheres on the line of sight: the nearer one's colour wins at the centre (depth test), and where
// two spheres interpenetrate side by side the seam follows the impostor depth, not the sprite's square.
class RendererGl : public sph::test::GlTest {
protected:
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
};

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
