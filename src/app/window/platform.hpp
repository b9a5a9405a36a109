#pragma once
// What the window's frame loop needs from the platform it runs on. Two implementations, chosen by the
// build: platform_desktop.cpp (a GLFW window, OpenGL 3.3 core through glad, a loop that paces itself)
// and web/platform_web.cpp (emscripten's GLFW on a canvas, WebGL2 = OpenGL ES 3.0, the browser's
// animation frames).

#include <memory>
#include <string>

struct GLFWwindow;

namespace sph::app {

/// One frame at a time, so that the browser can call it from its animation frames.
class FrameLoop {
public:
    virtual ~FrameLoop() = default;
    /// Draws one frame; false once the window should close.
    virtual bool frame() = 0;
    /// After the last frame: the run's exit code.
    virtual int finish() = 0;
    /// A command from outside the window's own inputs (the page's buttons): "screenshot" writes what
    /// the player sees, "stats" the frames shown so far as a CSV (keepsFrameRows); each says the file
    /// it wrote in a "sphdemo: screenshot PATH" / "sphdemo: stats PATH" line. Unknown names say so.
    virtual void command(const std::string& name) = 0;
};

namespace platform {

/// "" when a window can open here, else the one line that says why not.
[[nodiscard]] std::string noDisplayReason();
/// The context's GLFW hints, set before the window is created.
void contextHints();
/// Once the context is current: loads its GL functions (false if they are missing) and asks for vsync.
[[nodiscard]] bool loadGl();
/// The context's name in messages ("OpenGL 3.3 core", "WebGL2").
[[nodiscard]] const char* contextName();
/// The window's content scale (its pixels per screen unit, for the panel's font).
[[nodiscard]] float contentScale(GLFWwindow* window);
/// The GLSL header Dear ImGui's OpenGL3 backend compiles with.
[[nodiscard]] const char* imguiGlsl();
/// Whether the loop must hold its own frame rate (the desktop without vsync); the browser's frames
/// come at the display's rate.
[[nodiscard]] bool pacesItself();
/// Whether the window keeps a row of figures per shown frame, for the page's stats.csv download (the
/// desktop writes stats.csv from headless runs instead, and keeps nothing).
[[nodiscard]] bool keepsFrameRows();
/// Runs `loop` until its frame() says stop, then returns its finish(). In the browser it hands the
/// loop to the page's animation frames and does not return.
int runFrameLoop(std::unique_ptr<FrameLoop> loop);

}  // namespace platform
}  // namespace sph::app
