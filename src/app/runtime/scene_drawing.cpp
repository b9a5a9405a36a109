#include "app/runtime/scene_drawing.hpp"

#include "app/ui/inspector.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace sph::app {

render::OrbitCamera sceneCamera(const Scene& scene) {
    return render::OrbitCamera(scene.camera.eye, scene.camera.target, scene.camera.up, scene.camera.fovDeg);
}

namespace {

void uploadSolids(render::Renderer& r, const Snapshot& s) {
    if (!s.solidMeshes || s.solids.empty()) {
        r.uploadSolids({}, {}, {}, {});
        return;
    }
    std::vector<glm::vec3> pos, nrm;
    std::vector<std::uint32_t> idx;
    std::vector<render::Renderer::SolidGroup> groups;
    for (std::size_t k = 0; k < s.solids.size() && k < s.solidMeshes->size(); ++k) {
        const TriangleMesh& m = (*s.solidMeshes)[k];
        const SolidPose& p = s.solids[k];
        render::Renderer::SolidGroup g;
        g.firstIndex = idx.size();
        g.tint = p.body ? glm::vec3(0.80f, 0.50f, 0.26f) : p.dragged ? glm::vec3(0.86f, 0.78f, 0.45f) : glm::vec3(0.62f, 0.58f, 0.52f);
        for (const auto& t : m.triangles) {
            // flat shading: each triangle its own three vertices and the face normal
            const glm::vec3 a = p.position + p.orientation * m.vertices[t[0]];
            const glm::vec3 b = p.position + p.orientation * m.vertices[t[1]];
            const glm::vec3 c = p.position + p.orientation * m.vertices[t[2]];
            glm::vec3 n = glm::cross(b - a, c - a);
            const float l = glm::length(n);
            n = l > 0.0f ? n / l : glm::vec3(0.0f, 0.0f, 1.0f);
            for (const glm::vec3& v : {a, b, c}) {
                idx.push_back(static_cast<std::uint32_t>(pos.size()));
                pos.push_back(v);
                nrm.push_back(n);
            }
        }
        g.indexCount = idx.size() - g.firstIndex;
        groups.push_back(g);
    }
    r.uploadSolids(pos, nrm, idx, std::move(groups));
}

/// The inspected particle and its neighbours, highlighted, and its force terms as arrows.
void uploadInspector(render::Renderer& r, const Snapshot& s, const ViewSettings& view, std::vector<render::Renderer::LineGroup>& lines) {
    if (!s.inspection) {
        r.setHighlights({});
        return;
    }
    const glm::vec3 pinned = s.inspectedPosition;
    r.setHighlights({{s.neighborPositions, glm::vec3(1.0f, 0.40f, 0.62f)}, {{pinned}, glm::vec3(1.0f, 0.88f, 0.20f)}});
    if (!view.inspectorArrows) return;
    const std::vector<Stage> walk = walkStages(s.stages);
    for (const TermView& t : termViews(*s.inspection, s.stages))
        if (termRevealed(t.name, walk, view.walkShown)) lines.push_back({arrowSegments(pinned, t.value, s.params.spacing), t.colour});
}

void uploadMarker(const Snapshot& s, std::vector<render::Renderer::LineGroup>& lines) {
    if (!s.pointer) return;
    // a ring of the force's radius about the ray, and the ray itself through it
    const PointerForce& p = *s.pointer;
    const glm::vec3 d = p.direction;
    const glm::vec3 u = glm::normalize(glm::cross(d, std::abs(d.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0)));
    const glm::vec3 w = glm::cross(d, u);
    std::vector<glm::vec3> seg;
    constexpr int kSides = 48;
    for (int k = 0; k < kSides; ++k) {
        for (int e = 0; e < 2; ++e) {
            const double a = 2.0 * std::numbers::pi * (k + e) / kSides;
            seg.push_back(s.pointerCentre + p.radius_m * (static_cast<float>(std::cos(a)) * u + static_cast<float>(std::sin(a)) * w));
        }
    }
    seg.push_back(s.pointerCentre - p.radius_m * d);
    seg.push_back(s.pointerCentre + p.radius_m * d);
    lines.push_back({std::move(seg), p.strength >= 0.0f ? glm::vec3(1.0f, 0.55f, 0.15f) : glm::vec3(0.25f, 0.9f, 1.0f)});
}

}  // namespace

double uploadSnapshot(render::Renderer& r, const Snapshot& s, const ViewSettings& view) {
    r.setPositionFormat(view.positions);
    r.uploadParticles(s.positions, s.scalar);
    r.uploadDiffuse(s.diffuse, s.diffuseCounts);
    uploadSolids(r, s);
    std::vector<render::Renderer::LineGroup> lines;
    uploadMarker(s, lines);
    uploadInspector(r, s, view, lines);
    r.setMarkers(lines);
    if (!s.hasSurface) {
        r.uploadMesh({}, {}, {});
        return 0.0;
    }
    const auto t0 = std::chrono::steady_clock::now();
    r.uploadMesh(s.mesh.positions, s.mesh.normals, s.mesh.indices);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void drawSnapshot(render::Renderer& r, const render::OrbitCamera& camera, const Snapshot& s, const ViewSettings& view,
                  float spacing_m, int width, int height, int sceneLeft, int originX) {
    render::FrameView v;
    v.originX = originX;
    v.width = width;
    v.height = height;
    v.sceneLeft = sceneLeft;
    v.fovDeg = camera.fovDeg();
    v.view = camera.view() * glm::translate(glm::mat4(1.0f), s.tankOffset);  // the tank where its motion has it
    v.projection = camera.projection(static_cast<float>(width - sceneLeft) / static_cast<float>(height));
    render::ParticleStyle style;
    style.water = s.quantity == ColorQuantity::Water;
    style.colormap = colormapFor(s.quantity);
    style.rangeMin = s.rangeMin;
    style.rangeMax = s.rangeMax;
    style.radius_m = view.radiusSpacings * spacing_m;
    style.look = view.water;
    style.look.spacing_m = spacing_m;
    render::FrameContent content;
    content.particles = view.mode != RenderMode::Surface;
    content.water = view.mode == RenderMode::Water || view.mode == RenderMode::Surface;  // the surface alone: the mesh as water
    content.surface = showsSurface(view.mode) && s.hasSurface;
    r.draw(v, style, content);
}

Ray pickRay(const render::OrbitCamera& camera, const Snapshot& s, int width, int height, int sceneLeft, double px, double py) {
    const float w = static_cast<float>(std::max(1, width - sceneLeft)), h = static_cast<float>(std::max(1, height));
    const glm::mat4 view = camera.view() * glm::translate(glm::mat4(1.0f), s.tankOffset);
    const glm::mat4 inv = glm::inverse(camera.projection(w / h) * view);
    const float nx = 2.0f * (static_cast<float>(px) - static_cast<float>(sceneLeft)) / w - 1.0f;
    const float ny = 1.0f - 2.0f * static_cast<float>(py) / h;
    const glm::vec4 a = inv * glm::vec4(nx, ny, -1.0f, 1.0f), b = inv * glm::vec4(nx, ny, 1.0f, 1.0f);
    const glm::vec3 o = glm::vec3(a) / a.w, e = glm::vec3(b) / b.w;
    return {o, glm::normalize(e - o)};
}

}  // namespace sph::app
