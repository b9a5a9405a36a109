// The accuracy study, reduced ("tiny": seconds): each sweep's trade goes the expected way. Directions
// only, never absolute times (those depend on the machine; the README quotes the quick study's), and
// in the process's CPU time: wall time also counts what another program takes of the cores (under
// stress-ng --cpu 2 a dt sweep's wall-time cost once came out 8572 vs 9243 ms, the wrong way round).
// ctest runs it on one thread (tests/CMakeLists.txt says why).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "app/batch/study.hpp"

using namespace sph::app;
using ::testing::HasSubstr;

namespace {

const std::vector<StudyRow>& tinyStudy() {
    static const std::vector<StudyRow> rows = runAccuracyStudy(studyPlan("tiny"), SPHDEMO_ASSET_DIR);
    return rows;
}

std::vector<StudyRow> sweep(const std::string& study) {
    std::vector<StudyRow> out;
    for (const StudyRow& r : tinyStudy())
        if (r.study == study) out.push_back(r);
    return out;
}

}  // namespace

TEST(Study, EverySweepRunsAndEveryRowIsFinite) {
    for (const char* s : {"stiffness", "spacing", "kernel", "boundary", "surface_step"}) EXPECT_EQ(sweep(s).size(), 2u) << s;
    EXPECT_EQ(sweep("dt").size(), 3u);
    for (const StudyRow& r : tinyStudy()) {
        EXPECT_TRUE(std::isfinite(r.error) && r.error >= 0.0) << r.study << " " << r.value;
        EXPECT_GT(r.msPerSimS, 0.0) << r.study << " " << r.value;
        EXPECT_GT(r.cpuMsPerSimS, 0.0) << r.study << " " << r.value;
        EXPECT_GT(r.particles, 0u);
        EXPECT_GE(r.threads, 1);
    }
}

// B 1e3 -> 1e5 Pa: the bottom compresses ~rho0 g H / (gamma B), 14 % -> 0.14 % here; the adaptive step
// shrinks with c = sqrt(gamma B / rho0), so the steps (and the time) rise ~10x.
TEST(Study, StiffnessBuysDensityAccuracyWithSteps) {
    const auto r = sweep("stiffness");
    ASSERT_EQ(r.size(), 2u);
    EXPECT_LT(r[1].error, 0.2 * r[0].error) << "error falls as B rises";
    EXPECT_GT(r[1].steps, 4 * r[0].steps) << "the CFL step shrinks as c rises";
    EXPECT_GT(r[1].cpuMsPerSimS, r[0].cpuMsPerSimS) << "cost rises as B rises";
    EXPECT_NEAR(r[0].error, 100.0 * 1000.0 * 9.81 * 0.1 / (7.0 * 1e3), 0.5 * 14.0) << "about rho0 g H / (gamma B)";
}

// dt 2e-4 -> 5e-5 s at B = 1e5 (both inside the stability limit): 4x the steps, 4x the time, and no
// better density. 1.6 ms is 2.8 times the acoustic limit h / c = 0.57 ms: the tank at rest blows up
// (the guard retries, particles reach tens of m/s, the density error is large): the cheapest point
// is not stable.
TEST(Study, ShorterFixedStepCostsTimeAndBuysNoDensityAccuracy) {
    const auto r = sweep("dt");
    ASSERT_EQ(r.size(), 3u);
    EXPECT_GE(r[2].steps, 3.9 * static_cast<double>(r[1].steps)) << "ceil(frame / dt) steps a frame: 334 against 84";
    EXPECT_GT(r[2].cpuMsPerSimS, 1.5 * r[1].cpuMsPerSimS) << "cost rises as dt falls";
    EXPECT_TRUE(r[1].stable && r[2].stable);
    EXPECT_GT(r[2].error, 0.5 * r[1].error) << "no real gain below the limit";
    EXPECT_FALSE(r[0].stable) << "beyond the acoustic limit";
    EXPECT_GT(r[0].retries, 0u);
    EXPECT_GT(r[0].error, 10.0 * r[1].error);
    EXPECT_GT(r[0].maxSpeedMps, 10.0) << "a tank at rest";
    EXPECT_LT(r[1].maxSpeedMps, 0.5);
    EXPECT_THAT(studySummary(tinyStudy()), HasSubstr("dt (s) = 0.0016 was not stable: the blow-up guard retried"));
    EXPECT_THAT(studySummary(tinyStudy()), HasSubstr("the extra time buys a stable run (0.0016 blew up)"));
}

TEST(Study, FinerSpacingCostsMoreOnTheDamBreak) {
    const auto r = sweep("spacing");
    ASSERT_EQ(r.size(), 2u);
    EXPECT_GT(r[1].particles, 2 * r[0].particles);
    EXPECT_GT(r[1].cpuMsPerSimS, r[0].cpuMsPerSimS);
    EXPECT_LT(r[1].error, 25.0) << "the front stays within 25 % of Martin & Moyce";
}

// Equal h: the Mueller set reaches h, the cubic spline 2h, so it is cheaper and less accurate.
TEST(Study, MullerAtEqualHIsCheaperAndLessAccurateThanTheCubicSpline) {
    const auto r = sweep("kernel");
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[0].value, "cubic_spline");
    EXPECT_LT(r[1].cpuMsPerSimS, r[0].cpuMsPerSimS);
    EXPECT_GT(r[1].error, r[0].error);
}

// Wall particles cost neighbour work and buy the hydrostatic pressure near the walls.
TEST(Study, WallParticlesBuyPressureAccuracyOverTheClamp) {
    const auto r = sweep("boundary");
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[0].value, "clamp");
    EXPECT_LT(r[1].error, r[0].error);
    EXPECT_GT(r[1].cpuMsPerSimS, r[0].cpuMsPerSimS);
}

TEST(Study, FinerSurfaceStepBuysVolumeAccuracyWithTime) {
    const auto r = sweep("surface_step");
    ASSERT_EQ(r.size(), 2u);
    EXPECT_LT(r[1].error, r[0].error);
    EXPECT_GT(r[1].cpuMsPerSimS, r[0].cpuMsPerSimS);
}

// Surface tension: a finer spacing resolves the drop better and costs more (R = 0.1 m at 4 and 6
// spacings in the tiny plan: both oscillate, the Rayleigh error stays under 30 %).
TEST(Study, AFinerSpacingCostsMoreOnTheRayleighDrop) {
    const auto r = sweep("surface_tension");
    ASSERT_EQ(r.size(), 2u);
    EXPECT_TRUE(r[0].stable && r[1].stable) << "each drop oscillated (3 crossings or more) without a failure";
    EXPECT_GT(r[1].particles, 2 * r[0].particles);
    EXPECT_GT(r[1].cpuMsPerSimS, r[0].cpuMsPerSimS);
    for (const StudyRow& x : r) EXPECT_LT(x.error, 30.0) << x.value;
    EXPECT_THAT(studySummary(tinyStudy()), HasSubstr("Surface tension, a free drop's mode-2 frequency against Rayleigh's"));
}

// Viscosity: the explicit method's step shrinks as h^2 / (8 nu), so at honey's mu = 100 Pa s it takes
// more steps and more time than the implicit solve; at mu = 10 both decay the wave within 10 % of
// nu k^2 (the suite's Viscosity test holds them to 5 % over a longer run).
TEST(Study, ImplicitViscosityIsCheaperAtHoneysMu) {
    const auto r = sweep("viscosity");
    ASSERT_EQ(r.size(), 4u) << "explicit and implicit at mu = 10 and 100";
    EXPECT_EQ(r[0].method, "explicit");
    EXPECT_EQ(r[1].method, "implicit");
    for (const StudyRow& x : r) EXPECT_TRUE(x.stable) << x.method << " mu " << x.value;
    EXPECT_LT(r[0].error, 10.0);
    EXPECT_LT(r[1].error, 10.0);
    EXPECT_GT(r[2].steps, 3 * r[3].steps) << "mu = 100: the viscous limit against the CFL step";
    EXPECT_GT(r[2].cpuMsPerSimS, r[3].cpuMsPerSimS);
    EXPECT_THAT(studySummary(tinyStudy()), HasSubstr("mu = 100 Pa s: explicit"));
    EXPECT_THAT(studyGnuplot(tinyStudy()), HasSubstr("set output 'study_viscosity.png'"));
    // the log-log plots before the overview unset the log scale: the overview's time axis sets it again
    const std::string gp = studyGnuplot(tinyStudy());
    EXPECT_LT(gp.rfind("unset logscale\n"), gp.rfind("set logscale x\nset terminal pngcairo noenhanced size 1500,1300"));
}

TEST(Study, CsvHasOneLinePerRunAndTheIssuesColumns) {
    const std::string csv = studyCsv(tinyStudy());
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(tinyStudy().size()) + 1);
    EXPECT_THAT(csv.substr(0, csv.find('\n')),
                HasSubstr("study,scene,parameter,value,error_measure,error_pct,wall_ms_per_sim_s,steps,particles,threads,stable,retries,"
                          "max_speed_mps"));
    const std::string summary = studySummary(tinyStudy());
    EXPECT_THAT(summary, HasSubstr("halving the error costs x"));
    EXPECT_THAT(studyGnuplot(tinyStudy()), HasSubstr("set output 'study_stiffness.png'"));
}

// The pressure-solver sweep: for each method and scene, its accuracy knob (B, the tolerance, the
// iterations) buys less compression with more time; and the summary compares them at one compression.
TEST(Study, EachPressureSolversKnobBuysCompressionWithTime) {
    const auto r = sweep("pressure_solver");
    ASSERT_EQ(r.size(), 12u) << "two runs per method on the tank and on the dam break";
    for (const char* scene : {"hydrostatic (narrowed tank)", "dam_break"}) {
        for (const char* method : {"wcsph", "dfsph", "pbf"}) {
            std::vector<StudyRow> runs;
            for (const StudyRow& x : r)
                if (x.scene == scene && x.method == method) runs.push_back(x);
            ASSERT_EQ(runs.size(), 2u) << scene << " " << method;
            const std::string label = std::string(scene) + ", " + method;
            EXPECT_TRUE(runs[0].stable && runs[1].stable) << label;
            EXPECT_LT(runs[1].compressionPct, 0.5 * runs[0].compressionPct) << label << ": the tighter setting compresses less";
            EXPECT_GT(runs[1].cpuMsPerSimS, runs[0].cpuMsPerSimS) << label << ": and costs more";
            if (std::string(scene) == "dam_break") {
                EXPECT_LT(runs[1].surgeErrPct, 15.0) << label;
            }
        }
    }
    EXPECT_THAT(studySummary(tinyStudy()), HasSubstr("average compression DFSPH costs x"));
    EXPECT_THAT(studySummary(tinyStudy()), HasSubstr("average compression PBF costs x"));
    EXPECT_THAT(studyGnuplot(tinyStudy()), HasSubstr("set output 'study_pressure_solver.png'"));
    EXPECT_THAT(studyCsv(tinyStudy()), HasSubstr(",method,compression_avg_pct,surge_err_pct,cpu_ms_per_sim_s\n"));
}
