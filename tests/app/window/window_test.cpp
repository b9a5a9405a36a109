// The window under Xvfb (xvfb-run, Debian's xvfb): it opens, draws with the panel, takes a screenshot
// through its own key path, records every simulated frame exactly once, and quits with 0.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/image_support.hpp"
#include "support/command.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

int run(const std::string& cmd, std::string& out) {
    const sph::test::CommandResult r = sph::test::runCommand(cmd);
    out = r.output;
    return r.code;
}

bool haveXvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

/// Skipped only where xvfb-run is missing and SPHDEMO_REQUIRE_GL is not 1 (CI sets it).
bool skipWithoutXvfb() {
    if (haveXvfb()) return false;
    const char* require = std::getenv("SPHDEMO_REQUIRE_GL");
    return !(require && std::string(require) == "1");
}

std::string inXvfb(const std::string& args, const std::string& screen = "1280x720x24") {
    return "xvfb-run -a -s '-screen 0 " + screen + "' " + std::string(SPHDEMO_BIN) + " " + args;
}

fs::path tempDir(const std::string& name) { return sph::test::freshTempDir("window", name); }

std::vector<fs::path> filesIn(const fs::path& dir, const std::string& prefix) {
    std::vector<fs::path> v;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().filename().string().rfind(prefix, 0) == 0) v.push_back(e.path());
    std::sort(v.begin(), v.end());
    return v;
}

}  // namespace

TEST(Window, OpensDrawsSixtyFramesWithPanelTakesScreenshotAndExitsZero) {
    if (skipWithoutXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
    const fs::path dir = tempDir("smoke");
    std::string out;
    const int rc = run(inXvfb("splash --quit-after 60 --press P@30 --out " + dir.string()), out);
    ASSERT_EQ(rc, 0) << out;
    EXPECT_THAT(out, HasSubstr("60 frames drawn"));
    const auto shots = filesIn(dir, "screenshot_");
    ASSERT_EQ(shots.size(), 1u) << out;
    const sph::test::Image img = sph::test::loadPng(shots[0]);
    ASSERT_EQ(img.width, 1280);
    ASSERT_EQ(img.height, 720);
    // The panel is in the screenshot: the controls' dark body at the left, the measurements window's
    // title bar (ImGui's dark theme: blue, (41, 74, 122), when focused, and the last window opened is)
    // somewhere in the lower right, and the scene's neutral grey background at the bottom middle.
    const glm::ivec3 body = img.at(200, 300), scene = img.at(700, 690);
    int titlePixels = 0;
    for (int y = 300; y < 716; ++y)
        for (int x = 900; x < 1276; ++x) {
            const glm::ivec3 c = img.at(x, y);
            if (std::abs(c.x - 41) < 12 && std::abs(c.y - 74) < 12 && std::abs(c.z - 122) < 12) ++titlePixels;
        }
    EXPECT_GT(titlePixels, 2000) << "no measurements window at the lower right";
    EXPECT_LT(body.x, 30) << "no panel body at the left";
    EXPECT_LE(std::abs(scene.x - scene.z), 6) << "the scene's neutral background should show beside the panel";
    fs::remove_all(dir);
}

// V starts a recording and V stops it. With the panel hidden (Tab) the recorded images are exactly the
// headless frames of the same scene, one after another: so not one simulated frame was lost or repeated,
// however the window's frame rate and the solver's step rate differed.
TEST(Window, RecordingHoldsEverySimulatedFrameExactlyOnce) {
    // The window's X visual and the headless framebuffer round a few pixels differently where spheres
    // cut the floor plane (seen: up to 27 of 76,800 as the block lands); neighbouring simulated frames
    // differ in 200+ pixels even at rest on the floor. So recorded image i must match headless frame
    // start + i to within 1e-3 of pixels, and match it at least 2x better than either neighbour frame.
    constexpr int kLevels = 2;
    constexpr double kSameShare = 1e-3;
    if (skipWithoutXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
    const fs::path dir = tempDir("record");
    std::string out;
    // recording from drawn frame 5 to 420: at least 20 simulated frames however slow the solver is
    // beside the drawing (under ThreadSanitizer 115 drawn frames held 8 to 10 of them)
    const int rc = run(inXvfb("free_fall --render points --size 320x240 --quit-after 450 --press Tab@0 --press V@5 --press V@420 --out " +
                              (dir / "window").string()),
                       out);
    ASSERT_EQ(rc, 0) << out;
    EXPECT_THAT(out, HasSubstr("recorded "));
    std::vector<fs::path> folders;
    for (const auto& e : fs::directory_iterator(dir / "window"))
        if (e.is_directory()) folders.push_back(e.path());
    ASSERT_EQ(folders.size(), 1u);
    const auto recorded = filesIn(folders[0], "frame_");
    ASSERT_GE(recorded.size(), 20u) << out;
    ASSERT_EQ(recorded.front().filename(), "frame_00000.png");
    char last[32];
    std::snprintf(last, sizeof last, "frame_%05zu.png", recorded.size() - 1);
    ASSERT_EQ(recorded.back().filename(), last) << "numbered without gaps";

    ASSERT_EQ(run(std::string(SPHDEMO_BIN) + " --headless free_fall --render points --size 320x240 --frames 80 --out " +
                      (dir / "headless").string(),
                  out),
              0)
        << out;
    const auto headless = [&](int k) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05d.png", k);
        return sph::test::loadPng(dir / "headless" / name);
    };
    const auto share = [&](const sph::test::Image& a, const sph::test::Image& b) {
        return sph::test::compareImages(a, b, kLevels).shareDiffering;
    };
    // Find the headless frame the recording started at, then require the rest to follow one by one.
    const sph::test::Image first = sph::test::loadPng(recorded[0]);
    int start = -1;
    for (int k = 0; k <= 80 && start < 0; ++k) {
        if (share(first, headless(k)) <= kSameShare) start = k;
    }
    ASSERT_GE(start, 0) << "the first recorded image is none of the simulated frames";
    for (int i = 0; i < static_cast<int>(recorded.size()) && start + i < 80; ++i) {
        const sph::test::Image img = sph::test::loadPng(recorded[static_cast<std::size_t>(i)]);
        const double same = share(img, headless(start + i));
        EXPECT_LE(same, kSameShare) << "recorded frame " << i << " is not simulated frame " << start + i;
        // Where the fluid is at rest, neighbouring frames are identical and say nothing about order.
        for (int k : {start + i - 1, start + i + 1}) {
            if (k < 0 || k > 80) continue;
            const sph::test::Image neighbour = headless(k);
            if (share(headless(start + i), neighbour) <= 2 * kSameShare) continue;
            EXPECT_LT(2 * same, share(img, neighbour)) << "recorded frame " << i << " looks more like frame " << k;
        }
    }
    fs::remove_all(dir);
}

// A scene with a fixed dt far past the limits (and no retries allowed) would blow up in its first frames;
// the window starts it at the panel's limit instead, says so, and runs.
TEST(Window, ASceneWithAnUnstableFixedDtStartsAtTheLimit) {
    const fs::path dir = fs::temp_directory_path() / "sphdemo_window_dt";
    fs::remove_all(dir);
    std::string out;
    const int rc = run(inXvfb("hard/corner_crash --size 320x240 --quit-after 20"
                              " --set mu=10 --set solver.adaptive_dt=false --set dt=0.05 --set solver.max_retries=0 --out " + dir.string()),
                       out);
    EXPECT_EQ(rc, 0) << out;
    EXPECT_THAT(out, HasSubstr("dt lowered to"));
    EXPECT_THAT(out, Not(HasSubstr("solver stopped")));
    fs::remove_all(dir);
}

TEST(Window, WithoutADisplaySaysSoInOneLineAndExitsNonZero) {
    std::string out;
    const int rc = run("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(SPHDEMO_BIN) + " splash", out);
    EXPECT_EQ(rc, 1);
    EXPECT_THAT(out, HasSubstr("no display"));
    EXPECT_THAT(out, HasSubstr("--headless"));
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
}

// Recording into a folder that cannot be created: the player is told, the demo goes on and exits 0.
TEST(Window, RecordingIntoAnUnwritableFolderSaysSoAndKeepsRunning) {
    if (skipWithoutXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
    const fs::path dir = tempDir("unwritable");
    fs::create_directories(dir);
    const fs::path file = dir / "a_file";  // a folder below a regular file cannot be created, even by root
    { std::FILE* f = std::fopen(file.c_str(), "w"); std::fputs("x", f); std::fclose(f); }
    std::string out;
    const int rc = run(inXvfb("free_fall --size 320x240 --quit-after 20 --press V@2 --press P@4 --out " + (file / "sub").string()), out);
    EXPECT_EQ(rc, 0) << out;
    EXPECT_THAT(out, HasSubstr("cannot record: cannot create the folder"));
    EXPECT_THAT(out, HasSubstr("cannot write"));  // the screenshot, too
    EXPECT_THAT(out, HasSubstr("20 frames drawn"));
    fs::remove_all(dir);
}

// The window takes scripted input: a pull at the centre of the view, a tilt and a shake, on a scene
// with obstacles; it draws them and exits cleanly.
TEST(Window, ScriptedPlayInputRunsInTheWindow) {
    if (skipWithoutXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
    const fs::path dir = tempDir("play");
    fs::create_directories(dir);
    // early times: the events fire within the first simulated frames even on a loaded machine
    std::ofstream(dir / "play.toml") << "[[event]]\ntime = 0.0\npointer = \"pull\"\nscreen = [0.5, 0.5]\n"
                                        "[[event]]\ntime = 0.02\nkey = \"Right\"\n[[event]]\ntime = 0.03\nkey = \"X\"\n"
                                        "[[event]]\ntime = 0.05\ndrag = 0\nto = [0.7, 0.25, 0.1]\n";
    std::string out;
    const int rc = run(inXvfb("obstacle_dam --size 640x360 --quit-after 90 --script " + (dir / "play.toml").string() + " --out " +
                              dir.string()),
                       out);
    ASSERT_EQ(rc, 0) << out;
    EXPECT_THAT(out, HasSubstr("tank tilted 0 deg about x, 5 deg about y"));
    EXPECT_THAT(out, HasSubstr("90 frames drawn"));
    fs::remove_all(dir);
}

// The inspector in the window: --inspect pins a particle, and N (paused) takes one step and reveals
// it stage by stage, each stage said on the terminal too; the seventh N starts the next step.
TEST(Window, TheInspectorWalksAPausedStepStageByStage) {
    if (skipWithoutXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
    const fs::path dir = tempDir("walk");
    std::string presses;
    for (int k = 0; k < 7; ++k) presses += " --press N@" + std::to_string(10 + 12 * k);
    std::string out;
    const int rc = run(inXvfb("dam_break --size 640x360 --paused --inspect 4000" + presses + " --quit-after 110 --out " + dir.string()), out);
    ASSERT_EQ(rc, 0) << out;
    EXPECT_THAT(out, HasSubstr("inspecting particle 4000"));
    for (const char* line : {"stage 1/6: neighbours: ", "stage 2/6: density: rho = ", "stage 3/6: pressure: a = ",
                             "stage 4/6: viscosity: a = ", "stage 5/6: gravity: a = (+0, +0, -9.81)", "stage 6/6: integrate (dt = "})
        EXPECT_THAT(out, HasSubstr(line)) << out;
    // the seventh press: a new step, from its first stage again
    const auto first = out.find("stage 1/6"), again = out.rfind("stage 1/6");
    EXPECT_NE(first, again) << out;
    fs::remove_all(dir);
}

// --compare: two views side by side in the window, one camera, each half with its label.
TEST(Window, CompareShowsTheTwoRunsSideBySide) {
    if (skipWithoutXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
    const fs::path dir = tempDir("compare");
    std::string out;
    const int rc = run(inXvfb("--compare splash --left kernel=cubic_spline --right kernel=muller --right solver.h=0.05 --size 640x360 "
                              "--quit-after 60 --press P@50 --out " + dir.string()),
                       out);
    ASSERT_EQ(rc, 0) << out;
    EXPECT_THAT(out, HasSubstr("60 frames drawn"));
    const auto shots = filesIn(dir, "screenshot_");
    ASSERT_EQ(shots.size(), 1u) << out;
    const sph::test::Image img = sph::test::loadPng(shots[0]);
    ASSERT_EQ(img.width, 640);
    // each half shows fluid (viridis: saturated pixels) below its label, and its label's yellow title
    for (int half = 0; half < 2; ++half) {
        int fluid = 0, title = 0;
        for (int y = 0; y < 360; ++y)
            for (int x = 320 * half; x < 320 * half + 320; ++x) {
                const glm::ivec3 c = img.at(x, y);
                const int hi = std::max({c.x, c.y, c.z}), lo = std::min({c.x, c.y, c.z});
                if (y >= 90 && hi - lo > 60) ++fluid;
                if (y < 40 && c.x > 200 && c.y > 170 && c.z < 150) ++title;
            }
        EXPECT_GT(fluid, 2000) << "half " << half;
        EXPECT_GT(title, 20) << "half " << half << ": no label";
    }
    fs::remove_all(dir);
}

// The soak test, short: 1,500 drawn frames of a seeded random walk of inputs (sliders to their ends,
// kernel, method, walls, effects, resets, spacing and scene changes, recording, screenshots, the mouse
// force, pinning): no non-finite value, no particle outside the domain, the solver never stops (nor
// does the window's safety net have to go back), the heap in use less Dear ImGui's share at the home
// visits within 5 % of the second visit's, ImGui's share under its 4 MB ceiling, the program's own
// memory's trend within 5 %, and every file written is whole. Seeds 11 and 12 are the two
// that failed in 3 minutes (issue 27): the solver stopped after a live jump of h, memory grew.
class SoakSeed : public ::testing::TestWithParam<int> {};

TEST_P(SoakSeed, RandomWalkKeepsTheInvariants) {
    if (skipWithoutXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
    const fs::path dir = tempDir("soak" + std::to_string(GetParam()));
    std::string out;
    const int rc =
        run(inXvfb("--soak 1500 --soak-seed " + std::to_string(GetParam()) + " --size 640x360 --out " + dir.string(), "640x360x24"), out);
    EXPECT_EQ(rc, 0) << out.substr(out.size() > 4000 ? out.size() - 4000 : 0);
    EXPECT_THAT(out, HasSubstr("0 non-finite, 0 outside the domain, 0 solver stops, 0 restores"));
    EXPECT_THAT(out, HasSubstr("4 home visits"));
    EXPECT_THAT(out, Not(HasSubstr("FAILED")));
    // every file the walk wrote (screenshots, recordings) is whole; no part file is left
    int pngs = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (!e.is_regular_file()) continue;
        EXPECT_NE(e.path().extension(), ".part") << e.path();
        if (e.path().extension() == ".png") {
            ++pngs;
            EXPECT_FALSE(sph::test::loadPng(e.path()).empty()) << e.path();
        }
    }
    EXPECT_GT(pngs, 0);
    if (!HasFailure()) fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Window, SoakSeed, ::testing::Values(7, 11, 12), [](const auto& info) { return "Seed" + std::to_string(info.param); });
