// Scene files: every shipped scene loads, overrides and aliases work, and each kind of bad input gives
// one message naming the place (file:line or the --set option), the key and the allowed values.
#include <cstdio>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/frame_stats.hpp"
#include "sim/neighbors/neighborhood.hpp"
#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"
#include "support/sim_support.hpp"

using namespace sph;
using ::testing::HasSubstr;

namespace {

const char* kMinimal = R"(
effects = ["gravity", "pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [1.0, 1.0, 1.0]
[particles]
spacing = 0.05
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.5, 0.5, 0.5]
[solver]
h = 0.06
)";

std::string errorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
        (void)parseScene(text, "bad.toml", overrides);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST(Scenes, EveryShippedSceneLoadsAndMakesParticles) {
    int count = 0;
    for (const auto& e : std::filesystem::directory_iterator(std::string(SPHDEMO_ASSET_DIR) + "/scenes")) {
        if (e.path().extension() != ".toml") continue;
        const Scene s = loadScene(e.path());
        EXPECT_EQ(s.name, e.path().stem().string()) << "name must match the file";
        EXPECT_GT(s.particleCount(), 0u) << e.path();
        EXPECT_FALSE(s.describe().empty());
        ++count;
    }
    EXPECT_GE(count, 6);  // lecture, dam_break, hydrostatic, free_fall, droplet, the default
}

TEST(Scenes, LecturePresetIsTheSlideExactly) {
    const Scene s = test::shippedScene("lecture");
    EXPECT_EQ(s.particleCount(), 64000u);
    EXPECT_EQ(s.blocks.at(0).counts(s.params.spacing, s.domain), glm::ivec3(40, 40, 40));
    EXPECT_FLOAT_EQ(s.params.spacing, 0.018f);
    EXPECT_FLOAT_EQ(s.params.h, 0.055f);
    EXPECT_FLOAT_EQ(s.params.B, 3.0f);
    EXPECT_FLOAT_EQ(s.params.mu, 3.5f);
    EXPECT_FLOAT_EQ(s.params.dt, 0.001f);
    EXPECT_FLOAT_EQ(s.params.rho0, 1000.0f);
    EXPECT_EQ(s.params.gravity, glm::vec3(0.0f, 0.0f, -9.81f));
    EXPECT_EQ(s.domain.min, glm::vec3(-0.5f, -0.5f, 0.0f));
    EXPECT_EQ(s.domain.max, glm::vec3(0.5f, 0.5f, 1.0f));
    EXPECT_EQ(s.camera.eye, glm::vec3(1.0f, 2.0f, 1.5f));
    EXPECT_EQ(s.camera.target, glm::vec3(0.0f, 0.0f, 0.25f));
    // The lattice fills 0.72 m from the corner.
    const SolverSetup su = s.setup();
    EXPECT_NEAR(su.positions.front().x, -0.5f + 0.009f, 1e-6f);
    EXPECT_NEAR(su.positions.back().z, 0.72f - 0.009f, 1e-5f);
}

// The lecture's note: Mueller's support is h, not the spline's 2h, so 7.8x fewer neighbours, 122 against
// 948 at rest (the lattice's count).
TEST(Scenes, TheLecturesNoteCountsTheNeighboursOfEachKernel) {
    const Scene s = test::shippedScene("lecture");
    const int spline = latticeNeighborCount(2.0f * s.params.h, s.params.spacing);
    const int muller = latticeNeighborCount(s.params.h, s.params.spacing);
    EXPECT_EQ(spline, 948);
    EXPECT_EQ(muller, 122);
    EXPECT_NEAR(static_cast<double>(spline) / muller, 7.8, 0.05);
    EXPECT_TRUE(test::notesSay(s, "7.8x fewer neighbours (122 against 948 in the lattice)"));
}

// The honey's note: explicit, its viscosity limits the step to 0.125 h^2 rho0 / mu = 0.405 ms, 42 steps
// a 1/60 s frame; implicit, the CFL's limit at the stream's 1 m/s (5.56 ms) takes 3.
TEST(Scenes, TheHoneysNoteCountsTheStepsEachViscosityTakes) {
    const Scene implicitHoney = test::shippedScene("honey");
    EXPECT_TRUE(test::notesSay(implicitHoney, "0.41 ms, takes 42 steps a frame where the implicit one takes 3"));
    EXPECT_NEAR(0.125 * implicitHoney.params.h * implicitHoney.params.h * implicitHoney.params.rho0 / implicitHoney.params.mu, 0.405e-3, 1e-6);
    // implicit over its first second (184 steps: the first frames, before the stream is up to speed,
    // take 2), explicit over 10 frames (its limit holds from the first step)
    for (const std::string method : {"implicit", "explicit"}) {
        Solver solver(test::shippedScene("honey", {"viscosity.method=" + method}).setup());
        const int frames = method == "implicit" ? 60 : 10;
        int steps = 0;
        for (int f = 0; f < frames; ++f) steps += solver.advance(1.0 / 60.0);
        ASSERT_FALSE(solver.failed()) << method << ": " << solver.failure();
        if (method == "implicit") EXPECT_NEAR(steps / 60.0, 3.0, 0.1) << "steps a frame";
        else EXPECT_EQ(steps, 420) << "42 steps a frame";
    }
}

// The lecture's note: at B = 3 Pa the fluid barely resists, and its average compression passes 10 %
// within 0.15 s and 100 % by 0.3 s (measured: 9.8 % at 0.133 s, 40 % at 0.183 s, 92 % at 0.233 s,
// 130 % at 0.283 s, 156 % at 0.333 s).
TEST(Scenes, TheLecturesSoftFluidCompressesAsItsNoteSays) {
    const Scene s = test::shippedScene("lecture");
    EXPECT_TRUE(test::notesSay(s, "passes 10 % within 0.15 s and 100 % by 0.3 s"));
    Solver solver(s.setup());
    solver.prime();
    solver.advance(0.15);
    ASSERT_FALSE(solver.failed()) << solver.failure();
    const double at015 = *measure(solver).compressionAvgPct;
    solver.advance(0.15);
    ASSERT_FALSE(solver.failed()) << solver.failure();
    const double at03 = *measure(solver).compressionAvgPct;
    std::printf("lecture: average compression %.1f %% at 0.15 s, %.1f %% at 0.3 s\n", at015, at03);
    EXPECT_GT(at015, 10.0);
    EXPECT_GT(at03, 100.0);
}

TEST(Scenes, DottedOverridesAndLectureAliasesBothWork) {
    const Scene s = parseScene(kMinimal, "ok.toml",
                               {"solver.dt=0.0005", "B=1000", "mu=0.25", "kernel=muller", "boundary=particles",
                                "gamma=7", "rho0=998", "spacing=0.04", "h=0.08", "fluid.0.velocity=[1, 0, 0]"});
    EXPECT_FLOAT_EQ(s.params.dt, 0.0005f);
    EXPECT_FLOAT_EQ(s.params.B, 1000.0f);
    EXPECT_FLOAT_EQ(s.params.mu, 0.25f);
    EXPECT_EQ(s.params.kernel, KernelKind::Muller);
    EXPECT_EQ(s.params.boundary, BoundaryMethod::Particles);
    EXPECT_FLOAT_EQ(s.params.rho0, 998.0f);
    EXPECT_FLOAT_EQ(s.params.spacing, 0.04f);
    EXPECT_FLOAT_EQ(s.params.h, 0.08f);
    EXPECT_EQ(s.blocks[0].velocity, glm::vec3(1, 0, 0));
}

TEST(Scenes, TomlSyntaxErrorNamesFileLineAndColumn) {
    EXPECT_THAT(errorOf("effects = [\"gravity\"\n[domain]\n"), HasSubstr("bad.toml:"));
    EXPECT_THAT(errorOf("effects = [\"gravity\"\n[domain]\n"), HasSubstr("TOML syntax error"));
}

TEST(Scenes, UnknownKeyListsTheAllowedOnes) {
    const std::string e = errorOf(std::string(kMinimal) + "viscosityy = 3\n");
    EXPECT_THAT(e, HasSubstr("bad.toml:13: solver.viscosityy: unknown key"));
    EXPECT_THAT(e, HasSubstr("allowed in [solver]: h, B, gamma, rho0, mu, dt"));
}

TEST(Scenes, WrongTypeSaysWhatWasExpected) {
    EXPECT_THAT(errorOf(std::string(kMinimal) + "mu = \"thick\"\n"), HasSubstr("solver.mu: must be a number (got string)"));
}

TEST(Scenes, OutOfRangeValueGivesTheAllowedRangeAndUnit) {
    const std::string e = errorOf(std::string(kMinimal) + "dt = 0.5\n");
    EXPECT_THAT(e, HasSubstr("bad.toml:13: solver.dt: 0.5 is out of range; allowed: 1e-07 .. 0.05 s"));
}

TEST(Scenes, UnknownEffectListsTheKnownEffects) {
    const std::string e = errorOf(R"(effects = ["gravity", "surface_tention"])" "\n[domain]\nmin=[0,0,0]\nmax=[1,1,1]\n");
    EXPECT_THAT(e, HasSubstr("unknown effect 'surface_tention'; known: foam, gravity, pressure, surface_tension, viscosity"));
}

TEST(Scenes, UnknownKernelListsTheKernels) {
    EXPECT_THAT(errorOf(kMinimal, {"kernel=wendland"}),
                HasSubstr("--set kernel=wendland: solver.kernel: 'wendland' is not known; allowed: cubic_spline, muller, gaussian"));
}

TEST(Scenes, PressureSolverMethodAndItsKnobs) {
    const Scene d = parseScene(kMinimal, "m.toml", {"method=dfsph", "dfsph.tolerance_pct=0.01", "dfsph.warm_start=false"});
    EXPECT_EQ(d.params.method, PressureMethod::Dfsph);
    EXPECT_FLOAT_EQ(d.params.dfsph.tolerancePct, 0.01f);
    EXPECT_FALSE(d.params.dfsph.warmStart);
    EXPECT_THAT(d.describe(), HasSubstr("method      dfsph (divergence-free SPH: density tolerance 0.01 %"));
    const Scene p = parseScene(kMinimal, "m.toml", {"solver.method=pbf", "pbf.iterations=8", "pbf.scorr_k=0.1"});
    EXPECT_EQ(p.params.method, PressureMethod::Pbf);
    EXPECT_EQ(p.params.pbf.iterations, 8);
    EXPECT_THAT(p.describe(), HasSubstr("time step   pbf's own"));
    EXPECT_EQ(parseScene(kMinimal, "m.toml").params.method, PressureMethod::Wcsph);  // the lecture's, by default
    EXPECT_THAT(errorOf(kMinimal, {"method=sph"}), HasSubstr("--set method=sph: solver.method: 'sph' is not known; allowed: wcsph, dfsph, pbf"));
    EXPECT_THAT(errorOf(kMinimal, {"pbf.iterations=0"}), HasSubstr("pbf.iterations: 0 is out of range; allowed: 1 .. 100"));
    EXPECT_THAT(errorOf(kMinimal, {"dfsph.tolerance_pct=50"}), HasSubstr("dfsph.tolerance_pct: 50 is out of range; allowed: 0.0001 .. 10 %"));
    EXPECT_THAT(errorOf(kMinimal, {"dfsph.omega=1"}), HasSubstr("unknown key 'omega'; allowed in [dfsph]: tolerance_pct, divergence_tolerance_pct, max_iterations, warm_start, cfl, max_dt"));
}

// A scene's name never chooses where files go: the output folder is built from a safe form of it.
TEST(Scenes, TheOutputFolderNameIsASafeFormOfTheSceneName) {
    const auto folder = [](const std::string& name) {
        Scene s;
        s.name = name;
        return s.folderName();
    };
    EXPECT_EQ(folder("dam_break"), "dam_break");
    EXPECT_EQ(folder("../../elsewhere"), "elsewhere");
    EXPECT_EQ(folder("/etc/passwd"), "etc_passwd");
    EXPECT_EQ(folder("C:\\Windows"), "C_Windows");
    EXPECT_EQ(folder(""), "scene");
    EXPECT_EQ(folder(".."), "scene");
    EXPECT_EQ(folder("a\nb\tc\x01" "d"), "a_b_c_d");
    EXPECT_EQ(folder("Wave tank (2 m)"), "Wave_tank_2_m");
    EXPECT_EQ(folder(std::string(500, 'x')).size(), 64u);
    for (const std::string& n : std::vector<std::string>{"../../x", "/abs", "..", "a/../../b", std::string(300, '/')}) {
        const std::string f = folder(n);
        EXPECT_EQ(f.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_"), std::string::npos) << n;
        EXPECT_FALSE(f.empty());
    }
}

TEST(Scenes, BlockOutsideTheDomainIsRejected) {
    const std::string e = errorOf(kMinimal, {"fluid.0.max=[1.5, 0.5, 0.5]"});
    EXPECT_THAT(e, HasSubstr("fluid.0: block"));
    EXPECT_THAT(e, HasSubstr("lies outside the domain; allowed: inside [0, 0, 0] .. [1, 1, 1]"));
}

TEST(Scenes, MoreParticlesThanTheLimitIsRejected) {
    const std::string e = errorOf(kMinimal, {"particles.max_count=100"});
    EXPECT_THAT(e, HasSubstr("the fluid blocks make 1000 particles"));
    EXPECT_THAT(e, HasSubstr("more than the limit of 100"));
}

TEST(Scenes, UnknownOverrideKeyIsBadInput) {
    EXPECT_THAT(errorOf(kMinimal, {"solver.stiffness=3"}), HasSubstr("--set solver.stiffness=3: solver.stiffness: unknown key 'stiffness'"));
    EXPECT_THAT(errorOf(kMinimal, {"nonsense=3"}), HasSubstr("(or an alias: h, B, mu, dt, gamma, rho0, spacing, kernel, boundary, method)"));
    EXPECT_THAT(errorOf(kMinimal, {"fluid.3.min=[0,0,0]"}), HasSubstr("there is no fluid block '3'; the scene has 1"));
    EXPECT_THAT(errorOf(kMinimal, {"B"}), HasSubstr("expected KEY=VALUE"));
}

TEST(Scenes, OverrideValuesAreRangeCheckedLikeFileValues) {
    EXPECT_THAT(errorOf(kMinimal, {"B=-5"}), HasSubstr("--set B=-5: solver.B: -5 is out of range; allowed: 0.001 .. 1e+09 Pa"));
    EXPECT_THAT(errorOf(kMinimal, {"solver.max_retries=31"}), HasSubstr("solver.max_retries: 31 is out of range; allowed: 0 .. 30"));
}

// A value that is neither TOML nor plain text is refused, never thrown past the parser: a carriage
// return (a CRLF script or scene line) made the quoted fallback invalid TOML too, and its exception
// ended the program (the fuzzer's finding); bytes that are not UTF-8 are the other case.
TEST(Scenes, OverrideValuesWithControlCharactersOrBadBytesAreRefusedAsText) {
    EXPECT_THAT(errorOf(kMinimal, {"dt=&\"]\r"}), HasSubstr("solver.dt: must be a number (got string)"));
    EXPECT_THAT(errorOf(kMinimal, {"kernel=muller\r"}), HasSubstr("solver.kernel: 'muller\\x0d' is not known"));
    EXPECT_THAT(errorOf(kMinimal, {"kernel=\xff\xfe"}), HasSubstr(": the value is neither TOML nor text (Encountered invalid utf-8 sequence)"));
}

TEST(Scenes, SmoothingLengthMustSpanSeveralSpacings) {
    EXPECT_THAT(errorOf(kMinimal, {"h=0.01"}), HasSubstr("particle spacings; allowed: 1.2 .. 12 spacings"));
}

TEST(Scenes, MissingFileIsNamed) {
    try {
        (void)loadScene("/nonexistent/scene.toml");
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_THAT(e.what(), HasSubstr("/nonexistent/scene.toml: scene file not found"));
    }
}

TEST(Scenes, EffectsResolveToOnlyTheStagesThatAreNeeded) {
    EXPECT_EQ(stagesFor({Effect::Gravity}), (std::vector<Stage>{stageOf(Effect::Gravity), Stage::Integrate, Stage::Boundary}));
    EXPECT_EQ(stagesFor({Effect::Viscosity}),
              (std::vector<Stage>{Stage::Neighbors, Stage::Density, stageOf(Effect::Viscosity), Stage::Integrate, Stage::Boundary}));
    EXPECT_EQ(stagesFor({Effect::Gravity, Effect::Pressure, Effect::Viscosity}).size(), 7u);
}
