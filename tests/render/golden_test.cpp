// Headless frames against golden PNGs (tests/golden, cases.txt), and properties of the frames that
// hold whatever the goldens say: the background is where nothing is, fluid covers exactly where the
// particles project, and the colour legend's range is the data's range.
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

#include "../support/command.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "image_support.hpp"
#include "sim/scene/scene.hpp"

namespace fs = std::filesystem;
using sph::test::Image;

namespace {

int runQuiet(const std::string& args, std::string* output) {
    const sph::test::CommandResult r = sph::test::runCommand(std::string(SPHDEMO_BIN) + " " + args);
    *output = r.output;
    return r.code;
}

fs::path tempDir(const std::string& name) { return sph::test::freshTempDir("render", name); }

/// GL tests are skipped only where EGL cannot give a context at all, and never when
/// SPHDEMO_REQUIRE_GL=1 (CI on a machine like ours sets it: there a missing context is a failure).
bool glMissing(const std::string& output) {
    const bool missing = output.find("cannot render headless") != std::string::npos;
    const char* require = std::getenv("SPHDEMO_REQUIRE_GL");
    return missing && !(require && std::string(require) == "1");
}

struct GoldenCase {
    std::string name, scene, color, render = "points", extra;
    int frames = 0;
};

std::vector<GoldenCase> goldenCases() {
    std::vector<GoldenCase> cases;
    std::ifstream in(std::string(SPHDEMO_GOLDEN_DIR) + "/cases.txt");
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream ss(line);
        GoldenCase c;
        if (ss >> c.name >> c.scene >> c.frames >> c.color) {
            ss >> c.render;  // optional
            std::getline(ss, c.extra);  // the options after it, if any
            cases.push_back(c);
        }
    }
    return cases;
}

std::string frameFile(int frame) {
    char b[32];
    std::snprintf(b, sizeof b, "frame_%05d.png", frame);
    return b;
}

std::vector<std::vector<std::string>> readCsv(const fs::path& file) {
    std::vector<std::vector<std::string>> rows;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
        rows.push_back(cells);
    }
    return rows;
}

double cell(const std::vector<std::vector<std::string>>& rows, std::size_t row, const std::string& column) {
    const auto& header = rows.at(0);
    const auto it = std::find(header.begin(), header.end(), column);
    if (it == header.end()) throw std::runtime_error("no column " + column);
    return std::stod(rows.at(row).at(static_cast<std::size_t>(it - header.begin())));
}

}  // namespace

class Golden : public ::testing::TestWithParam<GoldenCase> {};

// Rendering is deterministic (the solver is bit-identical for any thread count, llvmpipe rasterises
// deterministically), so the tolerance is tight: it only absorbs a different CPU's rounding in the
// solver (FMA contraction under -march=native) shifting a few particles by a fraction of a pixel.
TEST_P(Golden, FrameMatchesGoldenImage) {
    const GoldenCase& c = GetParam();
    const fs::path dir = tempDir(c.name);
    std::string out;
    const int rc = runQuiet("--headless " + c.scene + " --render " + c.render + " --size 320x240 --frames " +
                                std::to_string(c.frames) + " --color " + c.color + " --out " + dir.string() + " " + c.extra,
                            &out);
    if (glMissing(out)) GTEST_SKIP() << "no EGL context on this machine: " << out;
    ASSERT_EQ(rc, 0) << out;
    const Image frame = sph::test::loadPng(dir / frameFile(c.frames));
    ASSERT_FALSE(frame.empty()) << "no " << frameFile(c.frames) << " in " << dir;
    const fs::path goldenFile = fs::path(SPHDEMO_GOLDEN_DIR) / (c.name + ".png");
    const Image golden = sph::test::loadPng(goldenFile);
    ASSERT_FALSE(golden.empty()) << goldenFile << " is missing: run scripts/update-goldens and look at the images";
    EXPECT_EQ(frame.width, c.extra.find("--size") == std::string::npos ? 320 : golden.width);
    EXPECT_EQ(frame.height, c.extra.find("--size") == std::string::npos ? 240 : golden.height);
    const sph::test::ImageDiff d = sph::test::compareImages(frame, golden, 24);
    EXPECT_LE(d.meanAbs, 0.5) << c.name << ": mean abs difference " << d.meanAbs << " (0..255); frame kept in " << dir;
    EXPECT_LE(d.shareDiffering, 0.005) << c.name << ": " << 100 * d.shareDiffering << " % of pixels differ by > 24";
    if (d.meanAbs <= 0.5 && d.shareDiffering <= 0.005) fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(ShippedScenes, Golden, ::testing::ValuesIn(goldenCases()),
                         [](const auto& info) { return info.param.name; });

TEST(GoldenCases, ListIsNotEmpty) { EXPECT_GE(goldenCases().size(), 4u); }

// `sphdemo compare`: each half equals the frame of the single run with that half's settings (the
// golden tolerance), below the label band; the labels are drawn (the band differs from the single
// run); and the frame matches tests/golden/compare_kernel.png below the band. (The labels hold ms per
// step, a measurement: they are not golden.) The command is the one scripts/update-goldens runs.
TEST(GoldenCompare, EachHalfIsTheSingleRunWithItsSettingsAndIsLabelled) {
    const fs::path dir = tempDir("compare");
    std::string out;
    const std::string left = "--set kernel=cubic_spline", right = "--set kernel=muller --set solver.h=0.05";
    int rc = runQuiet("compare splash --left kernel=cubic_spline --right kernel=muller --right solver.h=0.05 --frames 6 --size 640x300 --out " +
                          (dir / "both").string(),
                      &out);
    if (glMissing(out) || out.find("cannot render headless") != std::string::npos) GTEST_SKIP() << out;
    ASSERT_EQ(rc, 0) << out;
    EXPECT_NE(out.find("left  kernel=cubic_spline"), std::string::npos) << out;
    const Image both = sph::test::loadPng(dir / "both" / frameFile(6));
    ASSERT_EQ(both.width, 640);
    ASSERT_EQ(both.height, 300);
    const int band = 100;  // the labels: four lines at font scale 1 end above this row
    const auto rows = readCsv(dir / "both" / "compare.csv");
    ASSERT_EQ(rows.size(), 8u);  // header, frames 0..6
    int k = 0;
    for (const std::string& sets : {left, right}) {
        const fs::path single = dir / ("single" + std::to_string(k));
        rc = runQuiet("--headless splash " + sets + " --render points --frames 6 --size 320x300 --out " + single.string(), &out);
        ASSERT_EQ(rc, 0) << out;
        const Image one = sph::test::loadPng(single / frameFile(6));
        ASSERT_EQ(one.width, 320);
        const Image half = sph::test::crop(both, 320 * k, 0, 320, 300);
        const sph::test::ImageDiff below = sph::test::compareImages(sph::test::crop(half, 0, band, 320, 300 - band),
                                                                    sph::test::crop(one, 0, band, 320, 300 - band), 24);
        EXPECT_LE(below.meanAbs, 0.5) << "half " << k;
        EXPECT_LE(below.shareDiffering, 0.005) << "half " << k;
        const sph::test::ImageDiff label = sph::test::compareImages(sph::test::crop(half, 0, 0, 200, band), sph::test::crop(one, 0, 0, 200, band), 24);
        EXPECT_GT(label.shareDiffering, 0.05) << "half " << k << ": no label drawn over the view";
        // and its numbers are the single run's
        const auto stats = readCsv(single / "stats.csv");
        const std::string side = k == 0 ? "left_" : "right_";
        EXPECT_EQ(cell(rows, 7, side + "steps"), cell(stats, 7, "steps"));
        EXPECT_NEAR(cell(rows, 7, side + "compression_avg_pct"), cell(stats, 7, "compression_avg_pct"),
                    1e-4 * cell(stats, 7, "compression_avg_pct") + 1e-6);
        ++k;
    }
    const Image golden = sph::test::loadPng(fs::path(SPHDEMO_GOLDEN_DIR) / "compare_kernel.png");
    ASSERT_FALSE(golden.empty()) << "tests/golden/compare_kernel.png is missing: run scripts/update-goldens";
    const sph::test::ImageDiff g = sph::test::compareImages(sph::test::crop(both, 0, band, 640, 300 - band), sph::test::crop(golden, 0, band, 640, 300 - band), 24);
    EXPECT_LE(g.meanAbs, 0.5);
    EXPECT_LE(g.shareDiffering, 0.005);
    EXPECT_GT(cell(rows, 7, "right_ms_step"), 0.0);
    // each half its own colour scale (as its single run), unless --same-scale
    EXPECT_NE(cell(rows, 7, "left_color_max"), cell(rows, 7, "right_color_max"));
    rc = runQuiet("compare splash --left kernel=cubic_spline --right kernel=muller --right solver.h=0.05 --frames 3 --size 128x64 --same-scale --out " +
                      (dir / "same").string(),
                  &out);
    ASSERT_EQ(rc, 0) << out;
    const auto same = readCsv(dir / "same" / "compare.csv");
    for (std::size_t r = 1; r < same.size(); ++r) {
        EXPECT_EQ(cell(same, r, "left_color_max"), cell(same, r, "right_color_max"));
        EXPECT_EQ(cell(same, r, "left_color_min"), cell(same, r, "right_color_min"));
    }
    if (!HasFailure()) fs::remove_all(dir);
}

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
    ASSERT_EQ(rows.size(), 6u);
    for (std::size_t r = 2; r < rows.size(); ++r) {
        EXPECT_EQ(cell(rows, r, "color_min"), 0.0);
        EXPECT_NEAR(cell(rows, r, "color_max"), cell(rows, r, "max_speed_mps"), 1e-5 * cell(rows, r, "max_speed_mps"));
    }
    rc = runQuiet("--headless splash --frames 4 --size 64x48 --color density --out " + dir.string(), &out);
    ASSERT_EQ(rc, 0) << out;
    rows = readCsv(dir / "stats.csv");
    for (std::size_t r = 1; r < rows.size(); ++r) {
        const double lo = cell(rows, r, "color_min"), hi = cell(rows, r, "color_max");
        EXPECT_NEAR(0.5 * (lo + hi), 1000.0, 1e-2);
        EXPECT_NEAR((hi - 1000.0) / 10.0, cell(rows, r, "density_err_max_pct"), 1e-3 * cell(rows, r, "density_err_max_pct"));
    }
    fs::remove_all(dir);
}
