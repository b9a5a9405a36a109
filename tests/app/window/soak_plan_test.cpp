// The soak test's plan: the same seed gives the same walk; a tour of every scene first; a return home
// every kHomeEvery frames with the frames after it left alone; the registered effects' parameters drawn
// within their sliders' ranges and every listable effect among the toggles.
#include <set>

#include <gtest/gtest.h>

#include "app/window/soak.hpp"

using namespace sph;
using namespace sph::app;
using K = SoakAction::Kind;

namespace {

std::vector<std::pair<int, SoakAction>> walk(std::uint64_t seed, int frames) {
    SoakPlan plan(seed, {"splash", "dam_break", "hydrostatic"});
    std::vector<std::pair<int, SoakAction>> out;
    for (int f = 0; f < frames; ++f)
        for (const SoakAction& a : plan.at(f)) out.emplace_back(f, a);
    return out;
}

}  // namespace

TEST(SoakPlan, TheSameSeedGivesTheSameWalkAndAnotherSeedAnother) {
    const auto a = walk(11, 3000), b = walk(11, 3000), c = walk(12, 3000);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].first, b[k].first);
        EXPECT_EQ(describe(a[k].second), describe(b[k].second));
    }
    std::size_t same = 0;
    for (std::size_t k = 0; k < std::min(a.size(), c.size()); ++k) same += describe(a[k].second) == describe(c[k].second);
    EXPECT_LT(same, a.size() / 2) << "seeds 11 and 12 walk differently";
}

TEST(SoakPlan, ToursEverySceneThenReturnsHomeOnScheduleAndLeavesItsSamplesAlone) {
    const auto w = walk(3, 2 * SoakPlan::kHomeEvery + 1);
    std::vector<std::string> toured;
    for (const auto& [f, a] : w)
        if (f < 6 * SoakPlan::kActionEvery && a.kind == K::Scene) toured.push_back(a.name);
    EXPECT_EQ(toured, (std::vector<std::string>{"splash", "dam_break", "hydrostatic"}));
    int homes = 0;
    for (const auto& [f, a] : w) {
        if (a.kind == K::Home) {
            ++homes;
            EXPECT_EQ(f % SoakPlan::kHomeEvery, 0);
        }
        // the frames after a return home are the memory sample's
        if (f > SoakPlan::kHomeEvery && a.kind != K::Home) {
            EXPECT_GE(f % SoakPlan::kHomeEvery, 4 * SoakPlan::kActionEvery) << describe(a);
        }
    }
    EXPECT_EQ(homes, 2);
}

TEST(SoakPlan, EffectParametersAreDrawnInTheirSlidersAndEveryListableEffectIsToggled) {
    const auto w = walk(5, 60000);
    const std::vector<EffectParam> ps = soakParams();
    ASSERT_FALSE(ps.empty());
    std::set<int> toggled;
    int params = 0;
    for (const auto& [f, a] : w) {
        if (a.kind == K::Param) {
            ++params;
            ASSERT_LT(static_cast<std::size_t>(a.index), ps.size());
            const ParamSpec& s = *ps[static_cast<std::size_t>(a.index)].spec;
            EXPECT_EQ(a.name, std::string(s.label()));
            EXPECT_GE(a.value, std::min(0.0, static_cast<double>(s.panel.min)));
            EXPECT_LE(a.value, s.panel.max);
        }
        if (a.kind == K::Effect) toggled.insert(a.index);
    }
    EXPECT_GT(params, 50);
    EXPECT_EQ(toggled.size(), listableEffects().size());
}
