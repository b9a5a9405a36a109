// The browser's platform (platform.hpp): emscripten's GLFW on the page's canvas, a WebGL2 context
// (OpenGL ES 3.0: src/render/gles/glad/gl.h), and the frame loop run from the browser's animation
// frames.
#include <exception>
#include <iostream>

#include <emscripten/emscripten.h>
#include <emscripten/html5.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "app/window/platform.hpp"

namespace sph::app::platform {

namespace {

/// The loop the page's frames call; it lives as long as the page.
FrameLoop* pageLoop = nullptr;

void pageFrame() {
    try {
        if (pageLoop->frame()) return;
        emscripten_cancel_main_loop();
        pageLoop->finish();
    } catch (const std::exception& e) {
        // the desktop ends with the message; the page says it (web/index.html shows "sphdemo: " lines)
        emscripten_cancel_main_loop();
        std::cout << "sphdemo: stopped: " << e.what() << std::endl;
    }
}

}  // namespace

std::string noDisplayReason() { return ""; }

void contextHints() {
    glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_ES_API);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
}

bool loadGl() { return true; }  // linked, not loaded

const char* contextName() { return "WebGL2"; }

float contentScale(GLFWwindow*) { return static_cast<float>(emscripten_get_device_pixel_ratio()); }

const char* imguiGlsl() { return "#version 300 es"; }

bool pacesItself() { return false; }

bool keepsFrameRows() { return true; }

int runFrameLoop(std::unique_ptr<FrameLoop> loop) {
    pageLoop = loop.release();
    // 0 fps: at the browser's animation frames; simulate an infinite loop, so main does not return
    emscripten_set_main_loop(pageFrame, 0, true);
    return 0;
}

}  // namespace sph::app::platform

/// The page's buttons (web/index.html): FrameLoop::command.
extern "C" EMSCRIPTEN_KEEPALIVE void sphdemo_command(const char* name) {
    if (sph::app::platform::pageLoop && name) sph::app::platform::pageLoop->command(name);
}
