#include "app/scene_drawing.hpp"

#include <chrono>

namespace sph::app {

render::OrbitCamera sceneCamera(const Scene& scene) {
    return render::OrbitCamera(scene.camera.eye, scene.camera.target, scene.camera.up, scene.camera.fovDeg);
}

double uploadSnapshot(render::Renderer& r, const Snapshot& s, const ViewSettings& view) {
    r.setPositionFormat(view.positions);
    r.uploadParticles(s.positions, s.scalar);
    if (!s.hasSurface) {
        r.uploadMesh({}, {}, {});
        return 0.0;
    }
    const auto t0 = std::chrono::steady_clock::now();
    r.uploadMesh(s.mesh.positions, s.mesh.normals, s.mesh.indices);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void drawSnapshot(render::Renderer& r, const render::OrbitCamera& camera, const Snapshot& s, const ViewSettings& view,
                  float spacing_m, int width, int height, int sceneLeft) {
    render::FrameView v;
    v.width = width;
    v.height = height;
    v.sceneLeft = sceneLeft;
    v.fovDeg = camera.fovDeg();
    v.view = camera.view();
    v.projection = camera.projection(static_cast<float>(width - sceneLeft) / static_cast<float>(height));
    render::ParticleStyle style;
    style.water = s.quantity == ColorQuantity::Water;
    style.colormap = colormapFor(s.quantity);
    style.rangeMin = s.rangeMin;
    style.rangeMax = s.rangeMax;
    style.radius_m = view.radiusSpacings * spacing_m;
    render::FrameContent content;
    content.particles = view.mode != RenderMode::Surface;
    content.surface = showsSurface(view.mode) && s.hasSurface;
    r.draw(v, style, content);
}

}  // namespace sph::app
