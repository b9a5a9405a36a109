// The play input path without a person: the cursor's ray, picking an obstacle, the play keys, dragging,
// and the solver thread taking play commands.
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "app/runtime/frame_snapshot.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "app/runtime/script.hpp"
#include "app/runtime/sim_runner.hpp"
#include "sim/scene/scene.hpp"

using namespace sph;
using namespace sph::app;

namespace {

// How long a test waits for the solver thread before it calls it a hang: a guard, not a measurement
// (the assertions are on what arrives). 20 s was too short under ThreadSanitizer on a loaded machine.
constexpr int kPatienceS = 300;

Scene obstacleDam() { return loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/obstacle_dam.toml"); }

float distanceToRay(const Ray& r, glm::vec3 p) {
    const glm::vec3 d = p - r.origin;
    return glm::length(d - glm::dot(d, r.direction) * r.direction);
}

}  // namespace

// A ray through a point's projected pixel passes through the point (also right of a panel, and with
// the tank moved by its motion).
TEST(PlayInput, TheCursorRayPassesThroughWhatIsUnderIt) {
    const render::OrbitCamera cam({1.0f, -1.5f, 1.0f}, {0.0f, 0.0f, 0.2f}, {0.0f, 0.0f, 1.0f}, 45.0f);
    Snapshot s;
    for (const glm::vec3 offset : {glm::vec3(0.0f), glm::vec3(0.03f, 0.0f, 0.0f)}) {
        s.tankOffset = offset;
        const int w = 1280, h = 720, left = 380;
        const glm::vec3 p(0.1f, 0.05f, 0.15f);  // in the tank's frame
        const glm::mat4 view = cam.view() * glm::translate(glm::mat4(1.0f), offset);
        const glm::vec4 clip = cam.projection(static_cast<float>(w - left) / h) * view * glm::vec4(p, 1.0f);
        const glm::vec3 ndc = glm::vec3(clip) / clip.w;
        const double px = left + (ndc.x + 1.0) * 0.5 * (w - left), py = (1.0 - ndc.y) * 0.5 * h;
        const Ray r = pickRay(cam, s, w, h, left, px, py);
        EXPECT_LT(distanceToRay(r, p), 1e-4f);
        EXPECT_NEAR(glm::length(r.direction), 1.0f, 1e-5f);
    }
}

TEST(PlayInput, PickingFindsTheDraggableObstacleUnderTheCursor) {
    Solver solver(obstacleDam().setup());
    Snapshot s;
    fillSnapshot(solver, ColorQuantity::Speed, 0, 0, 1, s);
    ASSERT_EQ(s.solids.size(), 2u);
    const glm::vec3 box = s.solids[0].position;
    glm::vec3 hit(0.0f);
    const Ray down{box + glm::vec3(0.0f, 0.0f, 1.0f), {0.0f, 0.0f, -1.0f}};
    EXPECT_EQ(pickObstacle(s, down, {true, false}, hit), 0);
    EXPECT_NEAR(hit.z, box.z + 0.1f, 1e-4f) << "on the box's top face";
    EXPECT_EQ(pickObstacle(s, down, {false, false}, hit), -1) << "not draggable: not picked";
    const Ray miss{box + glm::vec3(0.3f, 0.0f, 1.0f), {0.0f, 0.0f, -1.0f}};
    EXPECT_EQ(pickObstacle(s, miss, {true, false}, hit), -1);
    // the drag point stays on the plane through the grab point facing the camera
    const glm::vec3 grab = hit, forward(0.0f, 1.0f, 0.0f);
    const glm::vec3 to = dragPoint(Ray{{0.5f, -1.0f, 0.3f}, glm::normalize(glm::vec3(0.1f, 1.0f, 0.0f))}, grab, forward);
    EXPECT_NEAR(to.y, grab.y, 1e-5f);
}

// The snapshot buffers are reused from frame to frame; a new scene with as many solids as the one before
// (ball_drop's two balls, then obstacle_dam's box and wall: the soak's walk does it) kept drawing and
// picking the old scene's shapes.
TEST(PlayInput, ANewSceneWithAsManySolidsBringsItsOwnShapes) {
    Solver balls(loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/ball_drop.toml").setup());
    Solver dam(obstacleDam().setup());
    ASSERT_EQ(balls.solids().size(), dam.solids().size());
    Snapshot reused, fresh;
    fillSnapshot(balls, ColorQuantity::Speed, 0, 0, 1, reused);
    fillSnapshot(dam, ColorQuantity::Speed, 0, 0, 2, reused);
    fillSnapshot(dam, ColorQuantity::Speed, 0, 0, 2, fresh);
    ASSERT_TRUE(reused.solidMeshes && fresh.solidMeshes);
    ASSERT_EQ(reused.solidMeshes->size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_EQ((*reused.solidMeshes)[k].vertices, (*fresh.solidMeshes)[k].vertices) << "solid " << k;
        EXPECT_EQ(reused.solidNames[k], fresh.solidNames[k]);
    }
    const glm::vec3 box = reused.solids[0].position;
    glm::vec3 hit(0.0f);
    EXPECT_EQ(pickObstacle(reused, Ray{box + glm::vec3(0.0f, 0.0f, 1.0f), {0.0f, 0.0f, -1.0f}}, {true, false}, hit), 0);
    EXPECT_NEAR(hit.z, box.z + 0.1f, 1e-4f) << "on the box's top face, not a ball's";
}

TEST(PlayInput, ArrowKeysTiltGravityUpToThirtyDegreesAndGLevelsIt) {
    PlaySettings play;
    SolverParams p;
    PlayKeyResult r;
    for (int k = 0; k < 8; ++k) ASSERT_TRUE(playKey("Right", play, p, r));
    EXPECT_TRUE(r.tilted);
    EXPECT_FLOAT_EQ(play.tiltY_deg, kMaxTiltDeg);
    EXPECT_NEAR(glm::length(p.gravity), 9.81f, 1e-4f);
    EXPECT_NEAR(p.gravity.x, 9.81f * std::sin(glm::radians(30.0f)), 1e-4f) << "the water runs toward +x";
    ASSERT_TRUE(playKey("G", play, p, r));
    EXPECT_NEAR(p.gravity.x, 0.0f, 1e-6f);
    EXPECT_NEAR(p.gravity.z, -9.81f, 1e-5f);
    PlayKeyResult shake;
    EXPECT_TRUE(playKey("X", play, p, shake));
    EXPECT_TRUE(shake.shake);
    EXPECT_FALSE(playKey("P", play, p, shake)) << "not a play key";
}

// The solver thread takes the play commands between frames and publishes what they did.
TEST(PlayInput, SimRunnerAppliesPlayCommandsAndPublishesThem) {
    SimRunner runner(obstacleDam(), 1.0 / 60.0, ColorQuantity::Speed, true);
    PointerForce p;
    p.origin = {0.5f, 0.2f, 1.0f};
    runner.play([p](Solver& s) { s.setPointer(p); });
    runner.play([](Solver& s) { s.dragObstacle(0, {0.6f, 0.2f, 0.1f}); });
    runner.requestStep();
    Snapshot s;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kPatienceS);
    bool seen = false;
    while (!seen && std::chrono::steady_clock::now() < deadline) {
        if (runner.take(s) && s.frame == 1) seen = true;
        else std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_TRUE(seen);
    ASSERT_TRUE(s.pointer.has_value());
    EXPECT_EQ(s.pointer->origin, p.origin);
    EXPECT_TRUE(s.solids[0].dragged);
    EXPECT_LT(s.solids[0].position.x, 0.8f) << "moved toward the target";
}

// The three snapshot buffers rotate between the solver and the drawing side and are refilled every
// frame; a refined scene's particle set stayed in each of them after a return to a smaller scene.
TEST(PlayInput, ASnapshotGivesBackWhatALargerSceneMadeItHold) {
    Solver dam(obstacleDam().setup());
    Scene small = obstacleDam();
    small.params.spacing *= 2.0f;
    Solver coarse(small.setup());
    ASSERT_GT(dam.state().size(), 2 * coarse.state().size() + 1024);
    Snapshot s;
    fillSnapshot(dam, ColorQuantity::Speed, 0, 0, 1, s);
    fillSnapshot(coarse, ColorQuantity::Speed, 0, 0, 2, s);
    const std::size_t n = coarse.state().size();
    EXPECT_LE(s.positions.capacity(), 2 * n + 1024);
    EXPECT_LE(s.ids.capacity(), 2 * n + 1024);
    EXPECT_LE(s.scalar.capacity(), 2 * n + 1024);
    EXPECT_EQ(s.positions.size(), n);
    // a frame that needs about as much as the last keeps its buffers
    const glm::vec3* before = s.positions.data();
    fillSnapshot(coarse, ColorQuantity::Speed, 1, 1, 2, s);
    EXPECT_EQ(s.positions.data(), before);
}
