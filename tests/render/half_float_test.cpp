// Half-float positions: the GPU's 16-bit packing round-trips within half precision.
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

