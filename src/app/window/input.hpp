#pragma once
// The window's GLFW input: keys (runtime/keys.hpp), the mouse's orbit, pan and zoom, the mouse force
// (Ctrl + drag), obstacle drags (Shift + drag) and the click that pins a particle. Dear ImGui's GLFW
// backend chains to these, and they respect io.WantCaptureMouse / WantCaptureKeyboard.

struct GLFWwindow;

namespace sph::app {

struct Demo;

/// Installs the callbacks on `window`, whose user pointer is `d` (before ImGui's backend installs its own).
void installInput(GLFWwindow* window, Demo& d);

}  // namespace sph::app
