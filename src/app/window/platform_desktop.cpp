// The desktop platform: a GLFW window with an OpenGL 3.3 core context, glad loading its functions,
// and a plain loop.
#include <cstdlib>

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "app/window/platform.hpp"

namespace sph::app::platform {

std::string noDisplayReason() {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((display && *display) || (wayland && *wayland)) return "";
    return "no display (DISPLAY and WAYLAND_DISPLAY are not set): run with --headless to render frames into a folder instead";
}

void contextHints() {
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
}

bool loadGl() {
    if (!gladLoadGL(glfwGetProcAddress)) return false;
    glfwSwapInterval(1);
    return true;
}

const char* contextName() { return "OpenGL 3.3 core"; }

float contentScale(GLFWwindow* window) {
    float xs = 1.0f, ys = 1.0f;
    glfwGetWindowContentScale(window, &xs, &ys);
    return ys;
}

const char* imguiGlsl() { return "#version 330"; }

bool pacesItself() { return true; }

bool keepsFrameRows() { return false; }

int runFrameLoop(std::unique_ptr<FrameLoop> loop) {
    while (loop->frame()) {
    }
    return loop->finish();
}

}  // namespace sph::app::platform
