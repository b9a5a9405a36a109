// Properties of headless frames that hold whatever the goldens say: the background is where nothing is,
// fluid covers exactly where the particles project, and the colour legend's range is the data's range.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

#include "support/csv_support.hpp"
#include "support/golden_support.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "support/image_support.hpp"
#include "sim/scene/scene.hpp"

namespace fs = std::filesystem;
using sph::test::Image;

using sph::test::GoldenCase;
using sph::test::glMissing;
using sph::test::goldenCases;
using sph::test::frameFile;
using sph::test::runQuiet;
using sph::test::readCsv;

namespace {
fs::path tempDir(const std::string& name) { return sph::test::renderTempDir(name); }
}  // namespace

class Golden : public ::testing::TestWithParam<GoldenCase> {};

// Frame 0 is the scene's initial lattice, known without the solver: every particle centre must land on
// a water pixel, every water pixel must lie within a sprite's radius of a projected centre, and the top
// corners (nothing drawn there) must show the background gradient.
TEST(FrameProperties, FluidCoversExactlyWhereParticlesProjectAndBackgroundElsewhere) {
    const fs::path dir = tempDir("properties");
    std::string out;
    const int rc = runQuiet("--headless dam_break --frames 0 --size 320x240 --color water --out " + dir.string(), &out);
    if (glMissing(out)) GTEST_SKIP() << out;
    ASSERT_EQ(rc, 0) << out;
    const Image img = sph::test::loadPng(dir / "frame_00000.png");
    ASSERT_FALSE(img.empty());

    const sph::Scene scene = sph::loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/dam_break.toml");
    const sph::SolverSetup setup = scene.setup();
    const sph::render::OrbitCamera cam = sph::app::sceneCamera(scene);
    const glm::mat4 viewProj = cam.projection(320.0f / 240.0f) * cam.view();
    const glm::mat4 view = cam.view();
    // Sprite radius in pixels: 0.5 spacings at the particle's depth.
    const float pixelsPerUnit = 0.5f * 240.0f / std::tan(0.5f * glm::radians(cam.fovDeg()));
    std::vector<float> reach(static_cast<std::size_t>(img.width) * img.height, -1.0f);  // max over sprites of r - d
    int centresOnWater = 0, centresInside = 0;
    for (const glm::vec3& p : setup.positions) {
        const glm::vec4 clip = viewProj * glm::vec4(p, 1.0f);
        const float x = (0.5f * clip.x / clip.w + 0.5f) * 320.0f, y = (0.5f - 0.5f * clip.y / clip.w) * 240.0f;
        const float depth = -(view * glm::vec4(p, 1.0f)).z;
        const float r = 0.5f * scene.params.spacing * pixelsPerUnit / depth;
        if (x < 0 || y < 0 || x >= 320 || y >= 240) continue;
        ++centresInside;
        if (sph::test::isWaterPixel(img.at(static_cast<int>(x), static_cast<int>(y)))) ++centresOnWater;
        for (int py = std::max(0, int(y - r - 3)); py <= std::min(239, int(y + r + 3)); ++py) {
            for (int px = std::max(0, int(x - r - 3)); px <= std::min(319, int(x + r + 3)); ++px) {
                const float d = std::hypot(px + 0.5f - x, py + 0.5f - y);
                float& m = reach[static_cast<std::size_t>(py) * 320 + px];
                m = std::max(m, r + 1.5f - d);
            }
        }
    }
    ASSERT_GT(centresInside, 1000);
    EXPECT_EQ(centresOnWater, centresInside) << "particle centres not drawn as water";
    int strayWater = 0, water = 0;
    for (int y = 0; y < 240; ++y) {
        for (int x = 0; x < 320; ++x) {
            if (!sph::test::isWaterPixel(img.at(x, y))) continue;
            ++water;
            if (reach[static_cast<std::size_t>(y) * 320 + x] < 0.0f) ++strayWater;
        }
    }
    EXPECT_GT(water, 2000);
    EXPECT_EQ(strayWater, 0) << "water pixels where no particle projects";
    // The background: a vertical grey gradient (shaders/background.frag), neutral in hue.
    for (int x : {2, 317}) {
        const glm::ivec3 top = img.at(x, 1), lower = img.at(x, 60);
        EXPECT_NEAR(top.x, 0.22 * 255, 3) << "x = " << x;
        EXPECT_LE(std::abs(top.x - top.z), 4);
        EXPECT_GT(top.x, lower.x) << "the gradient darkens downwards";
    }
    fs::remove_all(dir);
}

// The legend's ends (stats.csv color_min/max, the same numbers the panel prints under the colour bar)
// are the data's range: speed from 0 to the fastest particle, density symmetric about rho0 out to the
// largest deviation.
TEST(FrameProperties, LegendRangeMatchesTheData) {
    const fs::path dir = tempDir("legend");
    std::string out;
    int rc = runQuiet("--headless splash --frames 4 --size 64x48 --color speed --out " + dir.string(), &out);
    if (glMissing(out)) GTEST_SKIP() << out;
    ASSERT_EQ(rc, 0) << out;
    auto rows = readCsv(dir / "stats.csv");
    ASSERT_EQ(rows.lines(), 6u);
    for (std::size_t r = 2; r < rows.lines(); ++r) {
        EXPECT_EQ(rows.cell(r, "color_min"), 0.0);
        EXPECT_NEAR(rows.cell(r, "color_max"), rows.cell(r, "max_speed_mps"), 1e-5 * rows.cell(r, "max_speed_mps"));
    }
    rc = runQuiet("--headless splash --frames 4 --size 64x48 --color density --out " + dir.string(), &out);
    ASSERT_EQ(rc, 0) << out;
    rows = readCsv(dir / "stats.csv");
    for (std::size_t r = 1; r < rows.lines(); ++r) {
        const double lo = rows.cell(r, "color_min"), hi = rows.cell(r, "color_max");
        EXPECT_NEAR(0.5 * (lo + hi), 1000.0, 1e-2);
        EXPECT_NEAR((hi - 1000.0) / 10.0, rows.cell(r, "density_err_max_pct"), 1e-3 * rows.cell(r, "density_err_max_pct"));
    }
    fs::remove_all(dir);
}
