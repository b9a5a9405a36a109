#pragma once
// The one path from a Snapshot to pixels, shared by the window and headless frames: upload the live
// particles, then draw them with the scene's camera and the view settings.

#include "app/runtime/frame_snapshot.hpp"
#include "app/ui/panel.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"
#include "sim/scene/scene.hpp"

namespace sph::app {

/// The scene file's camera as an orbit camera.
[[nodiscard]] render::OrbitCamera sceneCamera(const Scene& scene);

/// Sends `s` to the GPU (positions in the chosen format, the colour scalar, and the surface mesh if it
/// has one). Returns the ms the mesh upload took (0 without a mesh).
double uploadSnapshot(render::Renderer& r, const Snapshot& s, const ViewSettings& view);

/// A ray in the tank's frame (the solver's coordinates), unit direction.
struct Ray {
    glm::vec3 origin{0.0f}, direction{0.0f, 0.0f, -1.0f};
};
/// The ray through pixel (px, py) of a width x height framebuffer whose 3D view starts at sceneLeft.
[[nodiscard]] Ray pickRay(const render::OrbitCamera& camera, const Snapshot& s, int width, int height, int sceneLeft, double px, double py);

/// Draws the uploaded particles into the bound framebuffer (width x height pixels).
void drawSnapshot(render::Renderer& r, const render::OrbitCamera& camera, const Snapshot& s, const ViewSettings& view,
                  float spacing_m, int width, int height, int sceneLeft = 0, int originX = 0);

}  // namespace sph::app
