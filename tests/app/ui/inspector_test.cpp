// The teaching views' content (ui/inspector.hpp): picking a particle with the cursor's ray, the kernel
// view's samples and marks, the terms and the stage-by-stage walk.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "app/batch/compare.hpp"
#include "app/runtime/frame_snapshot.hpp"
#include "app/ui/inspector.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "sim/effects/akinci_splines.hpp"
#include "sim/scene/scene.hpp"

using namespace sph;
using namespace sph::app;

namespace {

Scene shipped(const std::string& name, const std::vector<std::string>& o = {}) {
    return loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/" + name + ".toml", o);
}

/// The pixel (window coordinates, y down) where p projects in a width x height view.
glm::dvec2 project(const render::OrbitCamera& cam, glm::vec3 p, int width, int height) {
    const glm::vec4 c = cam.projection(static_cast<float>(width) / static_cast<float>(height)) * cam.view() * glm::vec4(p, 1.0f);
    return {(0.5 * c.x / c.w + 0.5) * width, (0.5 - 0.5 * c.y / c.w) * height};
}

}  // namespace

// A ray through a particle's projected centre picks it, for the particle nearest the camera and for
// one deep in the view whose sphere is in front of every other on that ray; empty space picks nothing.
TEST(Inspector, ARayThroughAParticlesProjectedCentrePicksThatParticle) {
    const Scene scene = shipped("dam_break");
    Solver solver(scene.setup());
    solver.prime();
    Snapshot s;
    fillSnapshot(solver, ColorQuantity::Speed, 0, 0, 1, s);
    const render::OrbitCamera cam = sceneCamera(scene);
    const int w = 1280, h = 720;
    const float radius = 0.5f * scene.params.spacing;
    // the nearest particle to the eye
    std::size_t nearest = 0;
    for (std::size_t i = 0; i < s.positions.size(); ++i)
        if (glm::distance(s.positions[i], cam.eye()) < glm::distance(s.positions[nearest], cam.eye())) nearest = i;
    // and the particle that sits first on the ray through the middle of the column's front face
    int checked = 0;
    for (const std::size_t i : {nearest, std::size_t{0}}) {
        std::size_t target = i;
        if (i == 0) {
            const glm::vec3 face(0.1f, 0.005f, 0.2f);
            for (std::size_t k = 0; k < s.positions.size(); ++k)
                if (glm::distance(s.positions[k], face) < glm::distance(s.positions[target], face)) target = k;
        }
        const glm::dvec2 px = project(cam, s.positions[target], w, h);
        const Ray ray = pickRay(cam, s, w, h, 0, px.x, px.y);
        const std::optional<std::size_t> picked = pickParticle(ray, s.positions, radius);
        ASSERT_TRUE(picked);
        EXPECT_EQ(s.ids[*picked], s.ids[target]) << "picked the particle at (" << s.positions[*picked].x << ", "
                                                 << s.positions[*picked].y << ", " << s.positions[*picked].z << ")";
        ++checked;
    }
    EXPECT_EQ(checked, 2);
    // right of a panel: the same particle at its pixel in the narrower view
    const int left = 380;
    const glm::vec4 c = cam.projection(static_cast<float>(w - left) / h) * cam.view() * glm::vec4(s.positions[nearest], 1.0f);
    const double x = left + (0.5 * c.x / c.w + 0.5) * (w - left), y = (0.5 - 0.5 * c.y / c.w) * h;
    const auto picked = pickParticle(pickRay(cam, s, w, h, left, x, y), s.positions, radius);
    ASSERT_TRUE(picked);
    EXPECT_EQ(s.ids[*picked], s.ids[nearest]);
    // the sky above the tank: nothing
    EXPECT_FALSE(pickParticle(pickRay(cam, s, w, h, 0, 5.0, 5.0), s.positions, radius));
}

// The plots are the kernel functions sampled on [0, support) (to float rounding: the two call sites may
// contract multiply-adds differently), per family (Mueller's: the kernel each
// role uses), and the marks are the pinned particle's neighbour distances.
TEST(Inspector, KernelPlotSamplesTheKernelFunctionsAndMarksTheNeighbours) {
    const float h = 0.05f;
    for (const KernelKind kind : {KernelKind::CubicSpline, KernelKind::Muller, KernelKind::Gaussian}) {
        const KernelPlot p = kernelPlot(kind, h, 64, nullptr);
        ASSERT_EQ(p.r.size(), 64u);
        ASSERT_EQ(p.w.size(), 64u);
        EXPECT_FLOAT_EQ(p.support, kernelSupport(kind, h));
        EXPECT_FLOAT_EQ(p.r.front(), 0.0f);
        EXPECT_LT(p.r.back(), p.support);
        EXPECT_FALSE(p.formulas.empty());
        // to 1e-5 of each function's largest value (h^2 - r^2 cancels near the edge: a last-bit difference
        // of the two call sites is a larger relative one there)
        const auto scale = [](const std::vector<float>& v) {
            float m = 0.0f;
            for (float x : v) m = std::max(m, std::abs(x));
            return 1e-5f * m;
        };
        const float ew = scale(p.w), ed = scale(p.dw), el = scale(p.lap);
        for (std::size_t k = 0; k < p.r.size(); ++k) {
            const float r = p.r[k];
            switch (kind) {
                case KernelKind::CubicSpline:
                    EXPECT_NEAR(p.w[k], CubicSpline{h}.W(r), ew);
                    EXPECT_NEAR(p.dw[k], CubicSpline{h}.dW(r), ed);
                    EXPECT_NEAR(p.lap[k], CubicSpline{h}.lap(r), el);
                    break;
                case KernelKind::Muller:
                    EXPECT_NEAR(p.w[k], Poly6{h}.W(r), ew);
                    EXPECT_NEAR(p.dw[k], Spiky{h}.dW(r), ed);
                    EXPECT_NEAR(p.lap[k], ViscosityKernel{h}.lap(r), el);
                    break;
                case KernelKind::Gaussian:
                    EXPECT_NEAR(p.w[k], Gaussian{h}.W(r), ew);
                    EXPECT_NEAR(p.dw[k], Gaussian{h}.dW(r), ed);
                    EXPECT_NEAR(p.lap[k], Gaussian{h}.lap(r), el);
                    break;
            }
        }
        EXPECT_GT(p.w.front(), 0.0f);
        EXPECT_LE(p.dw[p.dw.size() / 2], 0.0f);  // W falls
    }
    // switching h or the kernel changes the plot at once (it is a function of both, nothing cached)
    EXPECT_NE(kernelPlot(KernelKind::CubicSpline, 0.04f, 64, nullptr).w.front(), kernelPlot(KernelKind::CubicSpline, 0.05f, 64, nullptr).w.front());
    // the marks: the inspected particle's neighbour distances, every one inside the support
    const Scene scene = shipped("hydrostatic");
    Solver solver(scene.setup());
    solver.prime();
    solver.inspect(1234);
    ASSERT_TRUE(solver.inspection());
    const KernelPlot p = kernelPlot(scene.params.kernel, scene.params.h, 96, &*solver.inspection());
    EXPECT_EQ(p.marks, solver.inspection()->distances);
    ASSERT_FALSE(p.marks.empty());
    EXPECT_LT(*std::max_element(p.marks.begin(), p.marks.end()), p.support);
}

// With surface tension listed, the kernel view adds Akinci's two splines on the same r axis (and their
// formulas): the cohesion repulsive (negative) near r = 0 and attractive from about 0.27 H, the adhesion
// zero up to H/2 and positive beyond; without it, neither.
TEST(Inspector, KernelPlotShowsTheCohesionAndAdhesionSplinesWhenSurfaceTensionRuns) {
    const float h = 0.012f;
    EXPECT_TRUE(kernelPlot(KernelKind::CubicSpline, h, 64, nullptr, {Effect::Pressure, Effect::Viscosity}).effectCurves.empty());
    const KernelPlot plain = kernelPlot(KernelKind::CubicSpline, h, 64, nullptr);
    const KernelPlot p = kernelPlot(KernelKind::CubicSpline, h, 64, nullptr, {Effect::Pressure, Effect::SurfaceTension});
    ASSERT_EQ(p.effectCurves.size(), 2u);
    EXPECT_EQ(p.formulas.size(), plain.formulas.size() + 2);
    const float H = p.support;
    const effects::AkinciSplines sp(H);
    for (const KernelCurve& c : p.effectCurves) ASSERT_EQ(c.v.size(), p.r.size());
    for (std::size_t k = 0; k < p.r.size(); ++k) {
        const float r = p.r[k];
        EXPECT_FLOAT_EQ(p.effectCurves[0].v[k], sp.cohesion(r));
        EXPECT_FLOAT_EQ(p.effectCurves[1].v[k], sp.adhesion(r));
        if (r > 0.02f * H && r < 0.25f * H) {
            EXPECT_LT(p.effectCurves[0].v[k], 0.0f) << "repulsive at r = " << r / H << " H";
        }
        if (r > 0.3f * H && r < 0.98f * H) {
            EXPECT_GT(p.effectCurves[0].v[k], 0.0f) << "attractive at r = " << r / H << " H";
        }
        if (r <= 0.5f * H) {
            EXPECT_EQ(p.effectCurves[1].v[k], 0.0f);
        } else if (r < 0.98f * H) {
            EXPECT_GT(p.effectCurves[1].v[k], 0.0f);
        }
    }
}

// The terms the panel lists are those of the stages that run, in the walk's order; the walk reveals
// them one stage at a time.
TEST(Inspector, TermsAndTheStageWalkFollowTheScenesStages) {
    Inspection in;
    in.terms.pressure = {1, 0, 0};
    in.terms.walls = {0, 2, 0};
    in.terms.effects.assign(effectCount(), glm::vec3(0.0f));
    in.terms.effects[static_cast<std::size_t>(Effect::Viscosity)] = {0, 0, 3};
    in.terms.effects[static_cast<std::size_t>(Effect::Gravity)] = {0, 0, -9.81f};
    const std::vector<Stage> all = stagesFor({Effect::Gravity, Effect::Pressure, Effect::Viscosity});
    std::vector<std::string> names;
    for (const TermView& t : termViews(in, all)) names.emplace_back(t.name);
    EXPECT_EQ(names, (std::vector<std::string>{"pressure", "walls", "viscosity", "gravity", "sum"}));
    EXPECT_EQ(termViews(in, all).back().value, in.terms.sum());
    const std::vector<Stage> walk = walkStages(all);
    EXPECT_EQ(walk, (std::vector<Stage>{Stage::Neighbors, Stage::Density, stageOf(Effect::Pressure), stageOf(Effect::Viscosity), stageOf(Effect::Gravity),
                                        Stage::Integrate}));
    EXPECT_FALSE(termRevealed("pressure", walk, 2));  // neighbours and density shown
    EXPECT_TRUE(termRevealed("pressure", walk, 3));
    EXPECT_TRUE(termRevealed("walls", walk, 3));
    EXPECT_FALSE(termRevealed("gravity", walk, 4));
    EXPECT_TRUE(termRevealed("gravity", walk, 5));
    EXPECT_FALSE(termRevealed("sum", walk, 5));
    EXPECT_TRUE(termRevealed("sum", walk, 6));
    EXPECT_TRUE(termRevealed("sum", walk, -1));  // not walking: everything
    // gravity alone (free fall): one term, no neighbours or density in the walk
    const std::vector<Stage> fall = stagesFor({Effect::Gravity});
    names.clear();
    for (const TermView& t : termViews(in, fall)) names.emplace_back(t.name);
    EXPECT_EQ(names, (std::vector<std::string>{"gravity", "sum"}));
    EXPECT_EQ(walkStages(fall), (std::vector<Stage>{stageOf(Effect::Gravity), Stage::Integrate}));
    // DFSPH / PBF: the walls are inside the solve's pressure term
    in.pressureFromSolve = true;
    names.clear();
    for (const TermView& t : termViews(in, all)) names.emplace_back(t.name);
    EXPECT_EQ(names, (std::vector<std::string>{"pressure", "viscosity", "gravity", "sum"}));
    EXPECT_NE(walkLine(stageOf(Effect::Pressure), in).find("walls included"), std::string::npos);
}

// An arrow's length follows the acceleration (4 spacings per g) up to its cap, along the vector.
TEST(Inspector, ArrowsPointAlongTheTermWithALengthThatFollowsIt) {
    const float spacing = 0.02f;
    const auto seg = arrowSegments({0, 0, 0}, {0, 0, -9.81f}, spacing);
    ASSERT_EQ(seg.size(), 6u);
    EXPECT_NEAR(seg[1].z, -4.0f * spacing, 1e-6f);
    EXPECT_NEAR(arrowLength(1e4f, spacing), 15.0f * spacing, 1e-6f);
    EXPECT_TRUE(arrowSegments({0, 0, 0}, {0, 0, 0}, spacing).empty());
}
