// The panel's rules: a fixed dt kept within the running effects' limits (and why, in one line), h's
// support kept within the kernel's range.
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "app/ui/panel.hpp"
#include "app/runtime/sim_runner.hpp"
#include "sim/scene/scene.hpp"

using namespace sph;
using namespace sph::app;

// The panel's stability rule: dt never exceeds the CFL and viscous limits of the other parameters.
TEST(PanelRules, KeepDtStableLowersDtToTheTightestLimitAndSaysWhy) {
    const std::vector<Effect> kAll{Effect::Gravity, Effect::Pressure, Effect::Viscosity};
    SolverParams p;
    p.h = 0.03f;
    p.B = 1e6f;
    p.gamma = 7.0f;
    p.rho0 = 1000.0f;
    p.mu = 0.0f;
    p.dt = 0.001f;
    const std::string why = keepDtStable(p, kAll);
    const float c = std::sqrt(7.0f * 1e6f / 1000.0f);
    EXPECT_NEAR(p.dt, 0.4f * 0.03f / c, 1e-9f);
    EXPECT_NE(why.find("c dt / h <= 0.4"), std::string::npos) << why;
    EXPECT_EQ(keepDtStable(p, kAll), "") << "already stable: unchanged";
    p.B = 1.0f;
    p.mu = 1000.0f;
    p.dt = 0.001f;
    EXPECT_NE(keepDtStable(p, kAll).find("viscosity"), std::string::npos);
    EXPECT_NEAR(p.dt, 0.125f * 0.03f * 0.03f * 1000.0f / 1000.0f, 1e-9f);
}

// A kernel switch keeps h's support inside what a particle set can use (found by the soak test:
// splash's h = 1 spacing with Mueller's kernel, support h, left particles without neighbours and PBF
// threw one at 1e5 m/s).
// WCSPH under surface tension: B is kept at least at the cohesion's floor, sigma / (gamma 0.1 h)
// (2,381 Pa for sigma = 20 N/m, h = 1.2 cm, gamma = 7: SurfaceTension.WcsphAtTheStiffnessFloor* runs
// it); the incompressible solvers and a fluid without surface tension are left alone.
TEST(PanelRules, KeepStiffnessAboveEffectsRaisesBUnderSurfaceTension) {
    SolverParams p;
    p.method = PressureMethod::Wcsph;
    p.h = 0.012f;
    p.gamma = 7.0f;
    p.B = 3.0f;
    for (const EffectParam& e : effectParams())
        if (e.effect == Effect::SurfaceTension && e.spec->key == "sigma") setParamValue(p, *e.spec, 20.0f);
    const std::vector<Effect> st{Effect::Gravity, Effect::Pressure, Effect::Viscosity, Effect::SurfaceTension};
    const std::string why = keepStiffnessAboveEffects(p, st);
    EXPECT_NEAR(p.B, 20.0f / (7.0f * 0.1f * 0.012f), 1.0f);
    EXPECT_NE(why.find("B raised to 2.38e+03 Pa: surface tension sigma = 20 N/m"), std::string::npos) << why;
    EXPECT_EQ(keepStiffnessAboveEffects(p, st), "") << "at the floor: nothing to do";
    SolverParams soft = p;
    soft.B = 3.0f;
    EXPECT_EQ(keepStiffnessAboveEffects(soft, {Effect::Gravity, Effect::Pressure, Effect::Viscosity}), "") << "no surface tension";
    EXPECT_FLOAT_EQ(soft.B, 3.0f);
    soft.method = PressureMethod::Pbf;
    EXPECT_EQ(keepStiffnessAboveEffects(soft, st), "") << "PBF holds any stress at its tolerance";
    EXPECT_FLOAT_EQ(soft.B, 3.0f);
}

TEST(PanelRules, KeepSupportValidKeepsTheKernelsSupportBetweenItsLimits) {
    SolverParams p;
    const float spacing = 0.025f;
    p.h = spacing;  // splash's
    p.kernel = KernelKind::CubicSpline;
    EXPECT_EQ(keepSupportValid(p, spacing), "");  // support 2 spacings
    p.kernel = KernelKind::Muller;
    const std::string why = keepSupportValid(p, spacing);
    EXPECT_NEAR(p.h, 1.2f * spacing, 1e-6f);
    EXPECT_NE(why.find("h raised to 30 mm"), std::string::npos) << why;
    EXPECT_NE(why.find("1.2 .. 12 spacings"), std::string::npos) << why;
    p.kernel = KernelKind::Gaussian;  // support 3h
    p.h = 5.0f * spacing;
    EXPECT_NE(keepSupportValid(p, spacing).find("lowered"), std::string::npos);
    EXPECT_NEAR(kernelSupport(p.kernel, p.h), 12.0f * spacing, 1e-5f);
}

// The panel's line under the frame rate names which of the two is over its budget (the solver's wall
// time per simulated frame against the frame, the drawing's against 30 fps).
TEST(PanelRules, FrameBudgetNamesWhatHoldsTheDemoBack) {
    const double frame = 1.0 / 60.0;
    EXPECT_EQ(frameBudget(9.84, frame, 31.0), "solver 9.8 of 16.7 ms a frame, drawing 31.0 ms: both within budget");
    EXPECT_EQ(frameBudget(9.84, frame, 40.0), "solver 9.8 of 16.7 ms a frame, drawing 40.0 ms: the drawing holds the frame rate");
    EXPECT_EQ(frameBudget(25.0, frame, 20.0), "solver 25.0 of 16.7 ms a frame, drawing 20.0 ms: the solver holds the speed below real time");
    EXPECT_NE(frameBudget(25.0, frame, 40.0).find("both hold the demo back"), std::string::npos);
    EXPECT_EQ(frameBudget(25.0, 1.0 / 30.0, 0.0), "solver 25.0 of 33.3 ms a frame") << "a 30 fps scene's budget; drawing not measured";
}
