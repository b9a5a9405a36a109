// Teach from the command line: inspect.csv, scripted pins, compare's refusals and output.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <vector>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/cli_support.hpp"
#include "support/csv_support.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using sph::test::readCsv;
using sph::test::Result;
using sph::test::Table;
using sph::test::run;
using sph::test::slurp;
using sph::test::tempDir;

namespace {

/// A number of readCsv's table: row `r` (0 = frame 0), column `name`.
double number(const Table& t, std::size_t r, const std::string& name) { return std::stod(t.rows.at(r).at(t.col(name))); }

}  // namespace

TEST(TeachCli, InspectWritesTheParticlesTermsEveryFrameAndTheyAddUp) {
    const fs::path out = tempDir("inspect");
    const Result r = run("--headless hydrostatic --inspect 500 --frames 6 --set particles.spacing=0.02 --set solver.h=0.03 --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const Table rows = readCsv(out / "inspect.csv");
    ASSERT_EQ(rows.rows.size(), 7u);  // frames 0..6
    for (std::size_t k = 0; k < rows.rows.size(); ++k) {
        EXPECT_EQ(number(rows, k, "id"), 500.0);
        EXPECT_GT(number(rows, k, "density"), 900.0);
        EXPECT_GT(number(rows, k, "neighbors"), 10.0);
        for (const char* axis : {"x", "y", "z"}) {
            const double sum = number(rows, k, std::string("a_sum_") + axis), own = number(rows, k, std::string("a_solver_") + axis);
            EXPECT_NEAR(sum, own, 1e-3 + 1e-4 * std::abs(own)) << "frame " << k << " " << axis;
        }
    }
    EXPECT_NEAR(number(rows, 6, "a_gravity_z"), -9.81, 1e-6);
    EXPECT_EQ(number(rows, 6, "pressure_from_solve"), 0.0);  // WCSPH: the pressure term is the EOS force
}

TEST(TeachCli, AnInspectIdOutsideTheSceneExitsTwoAndWritesNothing) {
    const fs::path out = tempDir("inspect-bad");
    fs::remove_all(out);
    const Result r = run("--headless free_fall --inspect 4000000 --frames 2 --out " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr("--inspect 4000000: free_fall starts with"));
    EXPECT_THAT(r.output, HasSubstr("allowed: an id from 0 to"));
    EXPECT_FALSE(fs::exists(out));
    const Result n = run("--headless free_fall --inspect -3 --frames 2 --out " + out.string());
    EXPECT_EQ(n.code, 2);
    EXPECT_THAT(n.output, HasSubstr("allowed: an id from 0"));
    EXPECT_FALSE(fs::exists(out));
}

TEST(TeachCli, SceneNotesAreCheckedAndListed) {
    const Result c = run("--check lecture");
    EXPECT_EQ(c.code, 0);
    EXPECT_THAT(c.output, HasSubstr("try this: B = 3 Pa is the lecture's value"));
    const fs::path dir = tempDir("notes");
    fs::create_directories(dir);
    const auto write = [&](const std::string& notes) {
        std::ofstream(dir / "n.toml") << "name = \"n\"\nnotes = " << notes
                                      << "\neffects = [\"gravity\"]\n[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n"
                                         "[[fluid]]\nmin = [0.1, 0.1, 0.1]\nmax = [0.3, 0.3, 0.3]\n";
        return run("--check " + (dir / "n.toml").string());
    };
    EXPECT_EQ(write("[\"one\", \"two\"]").code, 0);
    Result r = write("\"just one\"");
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr("notes: must be an array of strings"));
    r = write("[\"ok\", 3]");
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr("every entry must be a string"));
    r = write("[\"" + std::string(300, 'x') + "\"]");
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr("allowed: 1 to 240"));
    r = write("[\"a\\nb\"]");
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr("control character"));
    std::string thirteen = "[";
    for (int k = 0; k < 13; ++k) thirteen += k ? ", \"a\"" : "\"a\"";
    r = write(thirteen + "]");
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr("at most 12"));
}

TEST(TeachCli, CompareRefusesBadSettingsBeforeWritingAnything) {
    const fs::path out = tempDir("compare-bad");
    fs::remove_all(out);
    Result r = run("compare splash --left solver.B=abc --right kernel=muller --frames 1 --out " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr("--left: "));
    EXPECT_THAT(r.output, HasSubstr("solver.B"));
    r = run("compare splash --left kernel=cubic_spline --right kernel=nonsense --frames 1 --out " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr("--right: "));
    r = run("compare splash --frames 1 --out " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr("give at least one setting to compare"));
    r = run("compare splash --left B --frames 1 --out " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr("is not KEY=VALUE"));
    r = run("compare splash --left kernel=muller --size 10x10 --out " + out.string());
    EXPECT_EQ(r.code, 2);
    r = run("compare splash --left render=mesh --right render=water --frames 1 --out " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr("render=mesh: allowed: points, surface, points+surface, water"));
    EXPECT_FALSE(fs::exists(out));
    const Result h = run("compare --help");
    EXPECT_EQ(h.code, 0);
    EXPECT_THAT(h.output, HasSubstr("--left"));
}

// Mesh vs screen space side by side (issue 22): render=MODE on a side is that side's drawing, named in
// its label and its summary line, not a scene key; the two halves differ although their runs are the same.
TEST(TeachCli, CompareDrawsEachSideInItsOwnMode) {
    const fs::path out = tempDir("compare-render");
    fs::remove_all(out);
    const Result r = run("compare splash --left render=surface --right render=water --color water --frames 2 --size 320x120 --out " +
                         out.string());
    if (r.output.find("cannot render headless") != std::string::npos) GTEST_SKIP() << r.output;
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("left  render=surface"));
    EXPECT_THAT(r.output, HasSubstr("right render=water"));
    EXPECT_TRUE(fs::exists(out / "frame_00002.png"));
    fs::remove_all(out);
}

// A script can pin and unpin (a replayable lesson): inspect.csv follows the events.
TEST(TeachCli, AScriptsInspectEventsPinAndUnpin) {
    const fs::path dir = tempDir("inspect-script");
    fs::create_directories(dir);
    std::ofstream(dir / "s.toml") << "[[event]]\ntime = 0.05\ninspect = 100\n[[event]]\ntime = 0.1\ninspect = -1\n";
    const fs::path out = dir / "out";
    const Result r = run("--headless free_fall --frames 9 --script " + (dir / "s.toml").string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const Table rows = readCsv(out / "inspect.csv");
    ASSERT_EQ(rows.rows.size(), 10u);
    // frame k's events run at its start (t = (k - 1) / 60): pinned in frames 4..6, the rows hold the id
    for (std::size_t frame = 0; frame < rows.rows.size(); ++frame) {
        const bool pinned = frame >= 4 && frame <= 6;
        const std::string& id = rows.rows[frame].at(rows.col("id"));
        EXPECT_EQ(!id.empty(), pinned) << "frame " << frame;
        if (pinned) {
            EXPECT_EQ(id, "100");
        }
    }
    std::ofstream(dir / "bad.toml") << "[[event]]\ntime = 0.05\ninspect = 4000\n";
    const Result b = run("--headless free_fall --frames 2 --script " + (dir / "bad.toml").string() + " --out " + (dir / "bad").string());
    EXPECT_EQ(b.code, 2);
    EXPECT_THAT(b.output, HasSubstr("inspect: allowed: a particle id from 0 to 3999, or -1 to stop"));
    EXPECT_FALSE(fs::exists(dir / "bad"));
}

// ---- faults on output: a full disk, a file-size limit, a kill -9 (README "Reliability") ----

