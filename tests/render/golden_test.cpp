// Headless frames against golden PNGs (tests/golden, cases.txt): each case rendered by the binary and
// compared within a stated tolerance.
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
