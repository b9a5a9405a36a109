// The effect seam, proven with an effect that only this test binary registers: a linear drag,
// a_i = -k v_i (scene table [drag], key k, 1/s). Nothing outside this file names it, yet it appears in
// the scene keys and their checks, --set, the stage list, --check, the solver's step (with its
// analytic decay), the inspector, stats.csv's ms_<stage> columns, inspect.csv and the soak's actions.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "app/record/inspect_csv.hpp"
#include "app/record/stats_csv.hpp"
#include "app/window/soak.hpp"
#include "sim/effects/effect.hpp"
#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"
#include "sim/stages/context.hpp"
#include "support/command.hpp"

using namespace sph;
using ::testing::HasSubstr;

namespace {

/// The whole effect: one class and one EffectInfo, as a new effect's file holds them.
class Drag final : public ForceEffect {
public:
    explicit Drag(int slot) : slot_(slot) {}
    void addForces(stages::Context& c) override {
        const float k = c.params.effectValues.get(slot_, 1.0f);
        for (std::size_t i = 0; i < c.size(); ++i) c.state.acceleration[i] -= k * c.state.velocity[i];
    }
    [[nodiscard]] glm::vec3 termOf(const stages::Context& c, std::size_t i) const override {
        return -c.params.effectValues.get(slot_, 1.0f) * c.state.velocity[i];
    }

private:
    int slot_;
};

Effect gDrag{};
int gSlot = -1;

EffectInfo dragEffect() {
    EffectInfo e;
    e.name = "drag";
    e.summary = "a linear drag, a = -k v (a test of the effect seam)";
    ParamSpec k;
    k.table = "drag";
    k.key = "k";
    k.unit = "1/s";
    k.help = "the drag rate";
    k.min = 0.0;
    k.max = 100.0;
    k.def = 1.0;
    k.panel = {.shown = true, .min = 0.0f, .max = 20.0f, .logarithmic = false, .format = "%.3g 1/s"};
    e.params.push_back(k);
    e.describe = [](const SolverParams& p) {
        char b[64];
        std::snprintf(b, sizeof b, "k = %g 1/s", static_cast<double>(p.effectValues.get(gSlot, 1.0f)));
        return std::string(b);
    };
    e.colour = {0.9f, 0.9f, 0.2f};
    e.create = [] { return std::make_unique<Drag>(gSlot); };
    return e;
}

// A cloud of particles moving at 1 m/s along x, nothing else acting on it.
const char* kCloud = R"(
effects = ["drag"]
[domain]
min = [-1.0, -1.0, -1.0]
max = [1.0, 1.0, 1.0]
[particles]
spacing = 0.05
[[fluid]]
min = [-0.1, -0.1, -0.1]
max = [0.1, 0.1, 0.1]
velocity = [1.0, 0.0, 0.0]
[solver]
dt = 0.001
adaptive_dt = false
[drag]
k = 2.0
)";

std::string text(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

TEST(EffectSeam, ASceneListsTheEffectAndItsKeysAreCheckedLikeEveryOther) {
    EXPECT_THAT(knownEffectNames(), HasSubstr("drag"));
    const Scene s = parseScene(kCloud, "cloud.toml");
    ASSERT_EQ(s.effects, (std::vector<Effect>{gDrag}));
    EXPECT_EQ(s.params.effectValues.get(gSlot, 1.0f), 2.0f);
    try {
        (void)parseScene(kCloud, "cloud.toml", {"drag.k=200"});
        FAIL() << "k = 200 was accepted";
    } catch (const SceneError& e) {
        EXPECT_THAT(e.what(), HasSubstr("--set drag.k=200: drag.k: 200 is out of range; allowed: 0 .. 100 1/s"));
    }
    try {
        (void)parseScene(std::string(kCloud) + "strength = 3\n", "cloud.toml");
        FAIL() << "an unknown key in [drag] was accepted";
    } catch (const SceneError& e) {
        EXPECT_THAT(e.what(), HasSubstr("drag.strength: unknown key; allowed in [drag]: k"));
    }
}

TEST(EffectSeam, ItIsAStageOfItsOwnInCheckAndInTheStep) {
    const Scene s = parseScene(kCloud, "cloud.toml");
    const std::string check = s.describe();
    EXPECT_THAT(check, HasSubstr("drag        k = 2 1/s"));
    EXPECT_THAT(check, HasSubstr("stages      drag -> integrate -> boundary"));
    Solver solver(s.setup());
    EXPECT_TRUE(solver.runs(stageOf(gDrag)));
    // symplectic Euler: v_{n+1} = v_n (1 - k dt), so after 100 steps of 1 ms v = (1 - 0.002)^100
    for (int n = 0; n < 100; ++n) solver.step(0.001f);
    const double expected = std::pow(1.0 - 2.0 * 0.001, 100.0);
    EXPECT_NEAR(solver.state().velocity[0].x, expected, 1e-5);
    EXPECT_NEAR(expected, std::exp(-0.2), 2e-4) << "within O(dt) of the exact exp(-k t)";
    EXPECT_GE(solver.stageMs(stageOf(gDrag)), 0.0);
}

TEST(EffectSeam, TheInspectorShowsItsTerm) {
    Solver solver(parseScene(kCloud, "cloud.toml").setup());
    solver.inspect(0);
    solver.step(0.001f);
    ASSERT_TRUE(solver.inspection());
    const Inspection& in = *solver.inspection();
    EXPECT_FLOAT_EQ(in.terms.effect(gDrag).x, -2.0f * in.velocity.x);
    EXPECT_FLOAT_EQ(in.terms.sum().x, in.terms.effect(gDrag).x);
    EXPECT_FLOAT_EQ(in.acceleration.x, in.terms.effect(gDrag).x) << "the solver's own acceleration";
}

TEST(EffectSeam, StatsAndInspectCsvHaveItsColumnsAndKeepEveryOtherInPlace) {
    const std::filesystem::path dir = test::freshTempDir("seam", "csv");
    std::filesystem::create_directories(dir);
    Solver solver(parseScene(kCloud, "cloud.toml").setup());
    solver.inspect(3);
    std::FILE* f = std::fopen((dir / "stats.csv").c_str(), "w");
    app::StatsCsv stats(f, solver, false, false);
    solver.resetTimers();
    solver.advance(1.0 / 60.0);
    ASSERT_TRUE(stats.row(1, 1.0 / 60.0, solver.report().steps, solver));
    std::fclose(f);
    const std::string csv = text(dir / "stats.csv");
    EXPECT_THAT(csv, HasSubstr(",ms_step,ms_drag,ms_integrate,ms_boundary,dt_limit,"));
    std::FILE* g = std::fopen((dir / "inspect.csv").c_str(), "w");
    app::writeInspectHeader(g);
    ASSERT_TRUE(app::writeInspectRow(g, 1, solver));
    std::fclose(g);
    const std::string inspect = text(dir / "inspect.csv");
    // appended after pressure_from_solve (the built-in effects registered later first: surface tension,
    // vorticity): the columns before it keep their places
    EXPECT_THAT(inspect, HasSubstr("a_external_z,a_sum_x,a_sum_y,a_sum_z,a_solver_x,a_solver_y,a_solver_z,pressure_from_solve,"
                                   "a_surface_tension_x,a_surface_tension_y,a_surface_tension_z,a_vorticity_x,a_vorticity_y,a_vorticity_z,"
                                   "a_drag_x,a_drag_y,a_drag_z\n"));
    std::istringstream rows(inspect);
    std::string header, row;
    std::getline(rows, header);
    std::getline(rows, row);
    EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ',')) << row;
    std::filesystem::remove_all(dir);
}

TEST(EffectSeam, TheSoakDrawsItsParameter) {
    bool found = false;
    for (const EffectParam& p : app::soakParams()) found = found || (p.effect == gDrag && p.spec->key == "k");
    EXPECT_TRUE(found);
}

int main(int argc, char** argv) {
    // the registration line a built-in effect has in effects/registry.cpp
    gDrag = registerEffect(dragEffect());
    gSlot = effectInfo(gDrag).params[0].slot;
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
