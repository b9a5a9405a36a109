// The water drawing mode's properties, drawn into an EGL offscreen target: absorption grows with the
// thickness (the floor's grid shows through a thin layer and not through a deep one), the depth filter
// flattens a flat surface's sprite bumps, and nothing changes outside the particles' silhouette (no halo).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

#include "render/camera.hpp"
#include "render/renderer.hpp"
#include "support/gl_support.hpp"
#include "support/image_support.hpp"

using namespace sph::render;

namespace {

constexpr float kSpacing = 0.02f;

/// A lattice block of water over the floor: x, y in [-half, half], `layers` layers from the floor up.
std::vector<glm::vec3> block(float half, int layers) {
    std::vector<glm::vec3> p;
    const int n = static_cast<int>(std::lround(2.0f * half / kSpacing));
    for (int k = 0; k < layers; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) p.emplace_back(-half + kSpacing * i, -half + kSpacing * j, 0.5f * kSpacing + kSpacing * k);
    return p;
}

double luminance(glm::ivec3 c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

/// The fine detail of the w x h patch at (x, y): the rms of the luminance less its 7 x 7 local mean, so
/// the floor's 1-2 pixel grid lines count and smooth gradients (the sky's reflection, a highlight) do not.
double contrast(const sph::test::Image& img, int x, int y, int w, int h) {
    double s2 = 0;
    for (int j = y; j < y + h; ++j)
        for (int i = x; i < x + w; ++i) {
            double mean = 0;
            for (int dj = -3; dj <= 3; ++dj)
                for (int di = -3; di <= 3; ++di) mean += luminance(img.at(i + di, j + dj));
            const double d = luminance(img.at(i, j)) - mean / 49.0;
            s2 += d * d;
        }
    return std::sqrt(s2 / (static_cast<double>(w) * h));
}

/// A closed box mesh (outward normals, flat per face) over the floor: x, y in [-half, half], z in [0, top].
void boxMesh(float half, float top, std::vector<glm::vec3>& pos, std::vector<glm::vec3>& nrm, std::vector<std::uint32_t>& idx) {
    pos.clear();
    nrm.clear();
    idx.clear();
    const glm::vec3 lo(-half, -half, 0.0f), hi(half, half, top);
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
            glm::vec3 n(0.0f);
            n[axis] = side ? 1.0f : -1.0f;
            const int a = (axis + 1) % 3, b = (axis + 2) % 3;
            const auto base = static_cast<std::uint32_t>(pos.size());
            for (int c = 0; c < 4; ++c) {
                glm::vec3 p;
                p[axis] = side ? hi[axis] : lo[axis];
                p[a] = (c & 1) ? hi[a] : lo[a];
                p[b] = (c & 2) ? hi[b] : lo[b];
                pos.push_back(p);
                nrm.push_back(n);
            }
            for (std::uint32_t t : {0u, 1u, 3u, 0u, 3u, 2u}) idx.push_back(base + t);
        }
}

}  // namespace

class RendererWater : public sph::test::GlTest {
protected:
    /// Draws the particles (none: the dry scene) as water seen by `cam` and reads the image back;
    /// `mesh`: the uploaded surface mesh instead (the surface mode).
    sph::test::Image draw(Renderer& r, const OrbitCamera& cam, const std::vector<glm::vec3>& pos, const ParticleStyle& style,
                          int w, int h, bool mesh = false) {
        r.uploadParticles(pos, {});
        OffscreenTarget target(w, h);
        target.bind();
        v_.width = w;
        v_.height = h;
        v_.fovDeg = cam.fovDeg();
        v_.view = cam.view();
        v_.projection = cam.projection(static_cast<float>(w) / static_cast<float>(h));
        FrameContent content;
        content.water = true;
        content.particles = !mesh;
        content.surface = mesh;
        r.draw(v_, style, content);
        sph::test::Image img;
        img.width = w;
        img.height = h;
        readPixelsUpright(w, h, img.rgb);
        return img;
    }
    static ParticleStyle waterStyle() {
        ParticleStyle s;
        s.water = true;
        s.radius_m = 0.5f * kSpacing;
        s.look.spacing_m = kSpacing;
        return s;
    }
    FrameView v_;
};

// Beer-Lambert: through 2 layers (4 cm) of water the floor's 10 cm grid keeps most of its contrast;
// under 30 layers (60 cm, 2.4 times the clarity depth) it is gone. Seen from above, the fine detail
// (the grid lines) of a patch in the middle of the block.
TEST_F(RendererWater, TheFloorsGridShowsThroughAThinLayerAndNotThroughADeepOne) {
    Renderer r({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 1.0f}, 40000);
    const OrbitCamera cam({0.0f, -0.25f, 1.6f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 40.0f);
    const ParticleStyle style = waterStyle();
    const int w = 320, h = 240, px = 120, py = 80, pw = 80, ph = 80;  // the patch: well inside the block
    const double dry = contrast(draw(r, cam, {}, style, w, h), px, py, pw, ph);
    const double thin = contrast(draw(r, cam, block(0.3f, 2), style, w, h), px, py, pw, ph);
    const double deep = contrast(draw(r, cam, block(0.3f, 30), style, w, h), px, py, pw, ph);
    std::printf("grid detail (luminance rms about its 7x7 mean): dry %.2f, under 4 cm %.2f, under 60 cm %.2f\n", dry, thin, deep);
    ASSERT_GT(dry, 3.0) << "the patch must hold grid lines";
    EXPECT_GT(thin, 0.5 * dry) << "a thin layer hides the floor";
    EXPECT_LT(deep, 0.15 * dry) << "the floor shows through deep water";
}

// A flat surface at rest: the sprites' hemispheres leave bumps of a particle's size, which the depth
// filter must remove. The normals made from the smoothed depth (as the shading makes them) over the
// block's top, away from its edges, stay within a few degrees of their mean; unfiltered they do not.
TEST_F(RendererWater, TheDepthFilterLeavesNoSpriteBumpsOnAFlatSurface) {
    Renderer r({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 1.0f}, 40000);
    const OrbitCamera cam({0.0f, -0.9f, 1.1f}, {0.0f, 0.0f, 0.1f}, {0.0f, 0.0f, 1.0f}, 40.0f);
    const std::vector<glm::vec3> pos = block(0.4f, 10);
    const auto rmsAngle = [&](ParticleStyle style) {
        draw(r, cam, pos, style, 320, 240);
        int w = 0, h = 0;
        const std::vector<float> d = r.readWaterDepth(w, h);
        const auto eye = [&](int i, int j) {
            const float z = d[static_cast<std::size_t>(j) * w + i];
            const float nx = 2.0f * (i + 0.5f) / w - 1.0f, ny = 2.0f * (j + 0.5f) / h - 1.0f;
            return glm::vec3(nx * z / v_.projection[0][0], ny * z / v_.projection[1][1], -z);
        };
        std::vector<glm::vec3> normals;
        // the top face's middle: rows and columns of the image's centre region (the block covers it)
        for (int j = h / 2 - 30; j < h / 2 + 30; ++j)
            for (int i = w / 2 - 60; i < w / 2 + 60; ++i) {
                const glm::vec3 p = eye(i, j);
                normals.push_back(glm::normalize(glm::cross(eye(i + 1, j) - p, eye(i, j + 1) - p)));
            }
        glm::vec3 mean(0.0f);
        for (const glm::vec3& n : normals) mean += n;
        mean = glm::normalize(mean);
        double s = 0;
        for (const glm::vec3& n : normals) {
            const double a = std::acos(std::clamp(static_cast<double>(glm::dot(n, mean)), -1.0, 1.0));
            s += a * a;
        }
        return std::sqrt(s / static_cast<double>(normals.size())) * 180.0 / 3.14159265358979;
    };
    ParticleStyle narrow = waterStyle(), bilateral = waterStyle(), raw = waterStyle();
    bilateral.look.filter = WaterFilter::Bilateral;
    raw.look.filterPasses = 0;
    const double aNarrow = rmsAngle(narrow), aBilateral = rmsAngle(bilateral), aRaw = rmsAngle(raw);
    std::printf("normals' rms deviation on a flat surface: unfiltered %.1f deg, narrow-range %.2f deg, bilateral %.2f deg\n",
                aRaw, aNarrow, aBilateral);
    EXPECT_GT(aRaw, 10.0) << "the sprites' bumps must be there to remove";
    EXPECT_LT(aNarrow, 4.0);
    EXPECT_LT(aBilateral, 4.0);
}

// No halo: the water changes no pixel farther than 2 pixels from the particles' sprites (the
// silhouette of the spheres the points mode would draw); the rest of the frame is the dry scene's.
TEST_F(RendererWater, NothingChangesOutsideTheParticlesSilhouette) {
    Renderer r({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 1.0f}, 40000);
    const OrbitCamera cam({1.0f, -1.6f, 1.0f}, {0.0f, 0.0f, 0.2f}, {0.0f, 0.0f, 1.0f}, 45.0f);
    std::vector<glm::vec3> pos = block(0.2f, 12);
    for (int k = 0; k < 20; ++k) pos.emplace_back(-0.3f + 0.03f * k, 0.25f, 0.5f + 0.01f * k);  // a string of drops
    const ParticleStyle style = waterStyle();
    const int w = 320, h = 240;
    const sph::test::Image dry = draw(r, cam, {}, style, w, h), wet = draw(r, cam, pos, style, w, h);
    std::vector<float> reach(static_cast<std::size_t>(w) * h, -1e9f);
    const glm::mat4 viewProj = v_.projection * v_.view;
    const float pixelsAtOne = 0.5f * h / std::tan(0.5f * glm::radians(v_.fovDeg));
    for (const glm::vec3& p : pos) {
        const glm::vec4 c = viewProj * glm::vec4(p, 1.0f);
        const float x = (0.5f * c.x / c.w + 0.5f) * w, y = (0.5f - 0.5f * c.y / c.w) * h;
        const float rad = style.look.splatRadius_m() * pixelsAtOne / c.w;
        for (int j = std::max(0, int(y - rad - 4)); j <= std::min(h - 1, int(y + rad + 4)); ++j)
            for (int i = std::max(0, int(x - rad - 4)); i <= std::min(w - 1, int(x + rad + 4)); ++i) {
                float& m = reach[static_cast<std::size_t>(j) * w + i];
                m = std::max(m, rad - std::hypot(i + 0.5f - x, j + 0.5f - y));
            }
    }
    int changedOutside = 0, changedInside = 0, inside = 0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const glm::ivec3 a = wet.at(i, j), b = dry.at(i, j);
            const int diff = std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
            const float m = reach[static_cast<std::size_t>(j) * w + i];
            if (m < -2.0f && diff > 2) ++changedOutside;
            if (m > 1.0f) {
                ++inside;
                if (diff > 2) ++changedInside;
            }
        }
    std::printf("pixels changed beyond 2 px of the sprites: %d; inside them: %d of %d\n", changedOutside, changedInside, inside);
    EXPECT_EQ(changedOutside, 0);
    EXPECT_GT(changedInside, inside * 9 / 10) << "the water must show where the particles are";
}

// The surface mode's mesh shaded as the same water: its thickness is the path inside the closed mesh
// (the depths where rays leave it less those where they enter), so a box 4 cm deep lets the grid
// through and one 60 cm deep does not, as with the particles.
TEST_F(RendererWater, TheSurfaceMeshAbsorbsByThePathInsideIt) {
    Renderer r({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 1.0f}, 16);
    const OrbitCamera cam({0.0f, -0.25f, 1.6f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 40.0f);
    const ParticleStyle style = waterStyle();
    const int w = 320, h = 240, px = 120, py = 80, pw = 80, ph = 80;
    std::vector<glm::vec3> pos, nrm;
    std::vector<std::uint32_t> idx;
    r.uploadMesh({}, {}, {});
    const double dry = contrast(draw(r, cam, {}, style, w, h, true), px, py, pw, ph);
    boxMesh(0.3f, 0.04f, pos, nrm, idx);
    r.uploadMesh(pos, nrm, idx);
    const double thin = contrast(draw(r, cam, {}, style, w, h, true), px, py, pw, ph);
    boxMesh(0.3f, 0.6f, pos, nrm, idx);
    r.uploadMesh(pos, nrm, idx);
    const sph::test::Image deepImage = draw(r, cam, {}, style, w, h, true);
    const double deep = contrast(deepImage, px, py, pw, ph);
    std::printf("grid detail under the mesh: dry %.2f, 4 cm %.2f, 60 cm %.2f\n", dry, thin, deep);
    ASSERT_GT(dry, 3.0);
    EXPECT_GT(thin, 0.5 * dry);
    EXPECT_LT(deep, 0.15 * dry);
    // and it is water: bluer than the dry floor in the middle
    const glm::ivec3 c = deepImage.at(w / 2, h / 2);
    EXPECT_GT(c.z, c.x + 20) << "deep water takes its colour";
}
