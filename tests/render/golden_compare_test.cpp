// The compare command's frame: each half equals its single run below the label band, the labels are
// drawn, and its numbers are the single runs'.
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
    ASSERT_EQ(rows.lines(), 8u);  // header, frames 0..6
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
        EXPECT_EQ(rows.cell(7, side + "steps"), stats.cell(7, "steps"));
        EXPECT_NEAR(rows.cell(7, side + "compression_avg_pct"), stats.cell(7, "compression_avg_pct"),
                    1e-4 * stats.cell(7, "compression_avg_pct") + 1e-6);
        ++k;
    }
    const Image golden = sph::test::loadPng(fs::path(SPHDEMO_GOLDEN_DIR) / "compare_kernel.png");
    ASSERT_FALSE(golden.empty()) << "tests/golden/compare_kernel.png is missing: run scripts/update-goldens";
    const sph::test::ImageDiff g = sph::test::compareImages(sph::test::crop(both, 0, band, 640, 300 - band), sph::test::crop(golden, 0, band, 640, 300 - band), 24);
    EXPECT_LE(g.meanAbs, 0.5);
    EXPECT_LE(g.shareDiffering, 0.005);
    EXPECT_GT(rows.cell(7, "right_ms_step"), 0.0);
    // each half its own colour scale (as its single run), unless --same-scale
    EXPECT_NE(rows.cell(7, "left_color_max"), rows.cell(7, "right_color_max"));
    rc = runQuiet("compare splash --left kernel=cubic_spline --right kernel=muller --right solver.h=0.05 --frames 3 --size 128x64 --same-scale --out " +
                      (dir / "same").string(),
                  &out);
    ASSERT_EQ(rc, 0) << out;
    const auto same = readCsv(dir / "same" / "compare.csv");
    for (std::size_t r = 1; r < same.lines(); ++r) {
        EXPECT_EQ(same.cell(r, "left_color_max"), same.cell(r, "right_color_max"));
        EXPECT_EQ(same.cell(r, "left_color_min"), same.cell(r, "right_color_min"));
    }
    if (!HasFailure()) fs::remove_all(dir);
}
