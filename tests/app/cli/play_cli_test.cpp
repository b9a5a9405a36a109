// Play from the command line: scripts drive the mouse force, keys and live changes; the play scenes' outputs.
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


fs::path writeFile(const fs::path& dir, const std::string& name, const std::string& text) {
    fs::create_directories(dir);
    std::ofstream(dir / name) << text;
    return dir / name;
}

}  // namespace

// Emitted and drained counts add up in stats.csv, and the budget holds. The PLY exports of a scene
// whose particle ids are no longer 0 .. n-1 (drained ones leave gaps, emitted ones count on) are whole:
// the writer used ids as row numbers and wrote past its rows (heap corruption, abort at frame 60).
TEST(PlayCli, FountainCountsAddUpInStatsCsvAndItsPlyExportsAreWhole) {
    const fs::path out = tempDir("fountain");
    const Result r = run("--headless fountain --frames 120 --export-every 60 --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const Table t = readCsv(out / "stats.csv");
    ASSERT_EQ(t.rows.size(), 121u);
    const std::size_t p = t.col("particles"), e = t.col("emitted"), d = t.col("drained");
    const long start = std::stol(t.rows[0][p]);
    for (const auto& row : t.rows) {
        EXPECT_EQ(std::stol(row[p]), start + std::stol(row[e]) - std::stol(row[d])) << "frame " << row[0];
        EXPECT_LE(std::stol(row[p]), 9000);
    }
    EXPECT_GT(std::stol(t.rows.back()[e]), 400) << "the nozzle ran";
    EXPECT_GT(std::stol(t.rows.back()[d]), 0) << "the overflow took water";
    for (const int frame : {60, 120}) {
        char name[32];
        std::snprintf(name, sizeof name, "particles_%05d.ply", frame);
        const std::string ply = slurp(out / name);
        const std::size_t body = ply.find("end_header\n") + 11;
        const long n = std::stol(t.rows[static_cast<std::size_t>(frame)][p]);
        ASSERT_THAT(ply, HasSubstr("element vertex " + std::to_string(n) + "\n")) << name;
        ASSERT_EQ(ply.size(), body + static_cast<std::size_t>(n) * 8u * 4u) << name;
        std::vector<float> v(static_cast<std::size_t>(n) * 8u);
        std::memcpy(v.data(), ply.data() + body, v.size() * sizeof(float));
        int empty = 0, nonFinite = 0;
        for (std::size_t k = 0; k < v.size(); k += 8) {
            for (std::size_t c = 0; c < 8; ++c) nonFinite += std::isfinite(v[k + c]) ? 0 : 1;
            empty += v[k + 6] > 0.0f ? 0 : 1;  // every row was written: a density, not a zero gap
        }
        EXPECT_EQ(nonFinite, 0) << name;
        EXPECT_EQ(empty, 0) << name << ": rows without a density";
    }
    fs::remove_all(out);
}

TEST(PlayCli, CheckListsTheScenesElementsAndTheirStages) {
    const Result a = run("--check ball_drop");
    ASSERT_EQ(a.code, 0) << a.output;
    EXPECT_THAT(a.output, HasSubstr("body 0      light ball: sphere"));
    EXPECT_THAT(a.output, HasSubstr("floats with 40 % of its volume under"));
    EXPECT_THAT(a.output, HasSubstr("-> integrate -> solids -> boundary"));
    const Result b = run("--check fountain");
    EXPECT_THAT(b.output, HasSubstr("emitter 0"));
    EXPECT_THAT(b.output, HasSubstr("drain 0"));
    EXPECT_THAT(b.output, HasSubstr("-> boundary -> sources"));
    const Result c = run("--check slosh");
    EXPECT_THAT(c.output, HasSubstr("-> gravity -> external -> integrate"));
    const Result d = run("--check splash");
    EXPECT_THAT(d.output, Not(HasSubstr("solids")));
    EXPECT_THAT(d.output, Not(HasSubstr("-> external")));
}

// --script drives the mouse force headless: the frames it pushes are marked, and it moves the fluid.
TEST(PlayCli, ScriptedPushMovesTheFluidAndIsMarkedInStats) {
    const fs::path dir = tempDir("script");
    const fs::path script = writeFile(dir, "push.toml", R"(
[[event]]
time = 0.1
pointer = "push"
ray = [0.1, 0.1, 1.0, 0.0, 0.0, -1.0]
strength = 100
radius = 0.06
[[event]]
time = 0.4
pointer = "release"
)");
    // a tank of water at rest (PBF), so whatever moves was pushed
    const fs::path tank = writeFile(dir, "tank.toml", R"(
effects = ["gravity", "pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.3]
[particles]
spacing = 0.01
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.1]
[solver]
method = "pbf"
h = 0.01
[boundary]
method = "particles"
)");
    const Result a = run("--headless " + tank.string() + " --frames 30 --script " + script.string() + " --out " + (dir / "a").string());
    ASSERT_EQ(a.code, 0) << a.output;
    const Result b = run("--headless " + tank.string() + " --frames 30 --out " + (dir / "b").string());
    ASSERT_EQ(b.code, 0) << b.output;
    const Table ta = readCsv(dir / "a" / "stats.csv"), tb = readCsv(dir / "b" / "stats.csv");
    const std::size_t ptr = ta.col("pointer"), ke = ta.col("kinetic_energy_J");
    EXPECT_EQ(ta.rows[3][ptr], "");
    EXPECT_EQ(ta.rows[7][ptr], "push");   // frame 7 ran from t = 0.1
    EXPECT_EQ(ta.rows[24][ptr], "push");
    EXPECT_EQ(ta.rows[26][ptr], "");      // released at 0.4 s (frame 24's end)
    // before the push the runs are the same; with it the fluid moves many times more
    EXPECT_EQ(ta.rows[6][ke], tb.rows[6][ke]);
    EXPECT_GT(std::stod(ta.rows[20][ke]), 10.0 * std::stod(tb.rows[20][ke]));
    // a cursor position works as well as a ray
    const fs::path screen = writeFile(dir, "screen.toml", "[[event]]\ntime = 0\npointer = \"pull\"\nscreen = [0.5, 0.5]\n");
    const Result c = run("--headless splash --frames 5 --script " + screen.string() + " --out " + (dir / "c").string());
    EXPECT_EQ(c.code, 0) << c.output;
    const Table tc = readCsv(dir / "c" / "stats.csv");  // another scene: its stage columns differ, the names do not
    EXPECT_EQ(tc.rows[3][tc.col("pointer")], "pull");
    fs::remove_all(dir);
}

TEST(PlayCli, ABadScriptExitsTwoWithItsLineAndWritesNothing) {
    const fs::path dir = tempDir("badscript");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"[[event]]\npointer = \"push\"\n", "bad.toml:1: event.0.time: is required"},
        {"[[event]]\ntime = 1\nkey = \"X\"\n[[event]]\ntime = 2\nkey = \"Q\"\n", "bad.toml:6: event.1.key: 'Q' is not known; allowed: Left, Right"},
        {"[[event]]\ntime = 1\npointer = \"poke\"\n", "event.0.pointer: 'poke' is not known; allowed: push, pull, release"},
        {"[[event]]\ntime = 1\npointer = \"push\"\n", "event.0.screen: a push or pull needs screen = [u, v] or ray"},
        {"[[event]]\ntime = 1\nset = \"particles.spacing=0.02\"\n", "changes the particle set; allowed live: solver, dfsph, pbf"},
        {"[[event]]\ntime = 1\nset = \"solver.B=-1\"\n", "solver.B: -1 is out of range"},
        {"[[event]]\ntime = 1\ndrag = 0\nto = [0, 0, 0]\n", "event.0.drag: names no obstacle; the scene has 0"},
        {"[[event]]\ntime = 1\nkey = \"X\"\nset = \"B=3\"\n", "needs exactly one of pointer, key, set, drag"},
        {"[[events]]\ntime = 1\n", "events: unknown key; allowed: event"},
        {"[[event]]\ntime = 1\nkey = \"X\"\nwhen = 3\n", "event.0.when: unknown key; allowed: time, pointer"},
    };
    for (const auto& [text, message] : cases) {
        const fs::path script = writeFile(dir, "bad.toml", text);
        const fs::path out = dir / "out";
        const Result r = run("--headless splash --frames 2 --script " + script.string() + " --out " + out.string());
        EXPECT_EQ(r.code, 2) << text;
        EXPECT_THAT(r.output, HasSubstr(message)) << text;
        EXPECT_FALSE(fs::exists(out)) << "nothing written for a bad script";
    }
    const Result missing = run("--headless splash --frames 2 --script /nonexistent/s.toml --out " + (dir / "out").string());
    EXPECT_EQ(missing.code, 2);
    EXPECT_THAT(missing.output, HasSubstr("/nonexistent/s.toml: script file not found"));
    fs::remove_all(dir);
}

TEST(PlayCli, TheShippedScriptRunsAsTheReadmeSays) {
    const fs::path out = tempDir("shipped_script");
    const Result r = run("--headless ball_drop --frames 34 --script " + std::string(SPHDEMO_ASSET_DIR) +
                         "/scripts/push_ball_drop.toml --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const Table t = readCsv(out / "stats.csv");
    EXPECT_EQ(t.rows[30][t.col("pointer")], "push");
    fs::remove_all(out);
}

// ---- teach: --inspect, scene notes, sphdemo compare (README "Teach") ----

