// The compare command's labels: each half names its settings, what they cost and the colour scale.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "app/batch/compare.hpp"
#include "app/runtime/frame_snapshot.hpp"
#include "app/ui/inspector.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "sim/scene/scene.hpp"

using namespace sph;
using namespace sph::app;

TEST(Compare, LabelsNameTheSettingsAndWhatTheyCost) {
    EXPECT_EQ(settingsText({}), "the scene as it is");
    EXPECT_EQ(settingsText({"kernel=muller", "solver.B=3000"}), "kernel=muller, solver.B=3000");
    Snapshot s;
    s.steps = 17;
    s.stats.compressionAvgPct = 0.85;
    s.stats.compressionMaxPct = 2.5;
    s.quantity = ColorQuantity::Speed;
    s.rangeMin = 0.0f;
    s.rangeMax = 2.5f;
    const auto l = compareLabel("kernel=muller", s, 12.5);
    ASSERT_EQ(l.size(), 4u);
    EXPECT_EQ(l[0], "kernel=muller");
    EXPECT_NE(l[1].find("12.5 ms/step"), std::string::npos) << l[1];
    EXPECT_NE(l[1].find("17 steps/frame"), std::string::npos) << l[1];
    EXPECT_EQ(l[2], "speed 0 .. 2.5 m/s");  // the colour scale, each half its own unless --same-scale
    EXPECT_NE(l[3].find("0.85 % avg"), std::string::npos) << l[3];
    Snapshot a = s, b = s;
    b.rangeMin = -1.0f;
    b.rangeMax = 1.0f;
    shareColorRange(a, b);
    EXPECT_EQ(a.rangeMin, -1.0f);
    EXPECT_EQ(b.rangeMax, 2.5f);
    StepCost c;
    s.msPerStep = 2.0;
    c.push(s);
    s.msPerStep = 4.0;
    s.steps = 17;
    c.push(s);
    EXPECT_DOUBLE_EQ(c.msPerStep(), 3.0);
    EXPECT_EQ(c.totalSteps(), 34);
}
