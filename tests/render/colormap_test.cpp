// The colour maps: viridis brightens monotonically, the diverging map is symmetric about its middle.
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
