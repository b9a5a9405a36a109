// The effect registry: the built-in effects in the order a step runs them, what each needs, the stage
// list derived from them, and the names and keys it refuses to register twice.
#include <algorithm>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/effects/effect.hpp"
#include "sim/step_limits.hpp"

using namespace sph;
using ::testing::HasSubstr;

TEST(Registry, BuiltInEffectsAreRegisteredInTheOrderAStepRunsThem) {
    ASSERT_GE(effectCount(), 5u);
    EXPECT_EQ(effectName(Effect::Pressure), "pressure");
    EXPECT_EQ(effectName(Effect::Viscosity), "viscosity");
    EXPECT_EQ(effectName(Effect::Gravity), "gravity");
    EXPECT_EQ(effectName(Effect::External), "external");
    EXPECT_EQ(effectInfo(Effect::Pressure).kind, EffectKind::Pressure);
    EXPECT_EQ(effectInfo(Effect::External).trigger, EffectTrigger::PlayInput);
    // what scenes may list, sorted by name; the external force is not among them
    EXPECT_EQ(knownEffectNames(), "foam, gravity, pressure, surface_tension, viscosity, vorticity");
    EXPECT_EQ(effectName(Effect::Foam), "foam");
    EXPECT_EQ(effectName(Effect::SurfaceTension), "surface_tension");
    EXPECT_EQ(effectName(Effect::Vorticity), "vorticity");
    EXPECT_EQ(effectInfo(Effect::Foam).kind, EffectKind::Observer);  // one-way: after the step's stages
    EXPECT_FALSE(effectFromName("external"));
    EXPECT_EQ(effectFromName("viscosity"), Effect::Viscosity);
    EXPECT_EQ(stageCount(), stageIndex(Stage::FirstEffect) + effectCount());
    EXPECT_EQ(stageName(stageOf(Effect::Viscosity)), "viscosity");
    EXPECT_EQ(stageName(Stage::Boundary), "boundary");  // the clamp keeps stats.csv's column name
}

TEST(Registry, StagesFollowWhatTheRunningEffectsNeedAndThePlayElements) {
    // gravity alone needs no neighbours; viscosity needs them, their density and the volumes
    EXPECT_EQ(stagesFor({Effect::Gravity}), (std::vector<Stage>{stageOf(Effect::Gravity), Stage::Integrate, Stage::Boundary}));
    const EffectNeeds v = needsOf({Effect::Viscosity});
    EXPECT_TRUE(v.neighbors && v.density && v.velocities && v.volumes);
    EXPECT_FALSE(needsOf({Effect::Gravity}).neighbors);
    // the scene elements' stages in their places: external before integrate, solids after, sources last
    const std::vector<Stage> all = stagesFor({Effect::Viscosity, Effect::Gravity, Effect::Pressure}, PlayStages{true, true, true});
    const std::vector<Stage> expected{Stage::Neighbors,           Stage::Density,         stageOf(Effect::Pressure),
                                      stageOf(Effect::Viscosity), stageOf(Effect::Gravity), stageOf(Effect::External),
                                      Stage::Integrate,           Stage::Solids,            Stage::Boundary,
                                      Stage::Sources};
    EXPECT_EQ(all, expected);
}

TEST(Registry, TheViscositysLimitIsDeclaredWithItsParameterAndNamesItsPrice) {
    const EffectInfo& v = effectInfo(Effect::Viscosity);
    // mu, then the [viscosity] table's method, wall friction and the implicit solve's two knobs
    ASSERT_EQ(v.params.size(), 5u);
    EXPECT_EQ(v.params[0].dottedKey(), "solver.mu");
    EXPECT_EQ(v.params[1].dottedKey(), "viscosity.method");
    EXPECT_EQ(v.params[2].dottedKey(), "viscosity.wall_friction");
    EXPECT_EQ(v.params[0].label(), "mu");
    ASSERT_TRUE(v.stepLimit);
    SolverParams p;
    p.h = 0.02f;
    p.mu = 10.0f;
    // dt <= 0.125 h^2 rho0 / mu (Morris et al. 1997)
    EXPECT_FLOAT_EQ(v.stepLimit->dt(p), 0.125f * 0.02f * 0.02f * 1000.0f / 10.0f);
    SolverParams implicit = p;
    setParamValue(implicit, v.params[1], 1.0f);
    EXPECT_TRUE(std::isinf(v.stepLimit->dt(implicit))) << "the implicit method lifts the viscous limit";
    const DtLimits l = dtLimits(p, {Effect::Pressure, Effect::Viscosity});
    ASSERT_NE(l.bindingEffect(), nullptr) << "mu = 10 Pa s binds before the acoustic limit of B = 3 Pa";
    EXPECT_EQ(l.bindingEffect()->spec->name, "viscous");
    // without pressure listed there is no acoustic limit; without viscosity no viscous one
    EXPECT_TRUE(std::isinf(dtLimits(p, {Effect::Viscosity}).cfl));
    EXPECT_TRUE(dtLimits(p, {Effect::Pressure}).effects.empty());
}

TEST(Registry, ANameOrAKeyIsRegisteredOnlyOnce) {
    EffectInfo dup;
    dup.name = "viscosity";
    try {
        registerEffect(dup);
        FAIL() << "a second viscosity was registered";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("'viscosity' is registered already"));
    }
    EffectInfo key;
    key.name = "thick";
    ParamSpec mu;
    mu.table = "solver";
    mu.key = "mu";
    key.params.push_back(mu);
    try {
        registerEffect(key);
        FAIL() << "solver.mu was registered twice";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("solver.mu belongs to the effect viscosity"));
    }
    EffectInfo stage;
    stage.name = "density";
    EXPECT_THROW(registerEffect(stage), std::invalid_argument) << "a fixed stage's name";
    EXPECT_EQ(effectCount(), 7u) << "a refused effect is not registered";
}

TEST(Registry, EffectValuesLeftAtTheirDefaultsCompareEqual) {
    EffectValues a, b;
    EXPECT_EQ(a, b);
    a.set(3, 2.5f);
    EXPECT_FALSE(a == b);
    EXPECT_EQ(a.get(3, 0.0f), 2.5f);
    EXPECT_EQ(a.get(1, 7.0f), 7.0f) << "an unset slot reads its default";
    b.set(3, 2.5f);
    EXPECT_EQ(a, b);
    a.reset(3);
    EXPECT_EQ(a.get(3, 1.0f), 1.0f);
}
