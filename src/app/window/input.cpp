#include "app/window/input.hpp"

#include <cmath>
#include <optional>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "app/window/demo.hpp"

namespace sph::app {

namespace {

Demo* demoOf(GLFWwindow* w) { return static_cast<Demo*>(glfwGetWindowUserPointer(w)); }

void onKey(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard) return;
    if (const std::optional<Key> k = keyFromGlfw(key)) demoOf(w)->keys.push_back(*k);
}

void onMouseButton(GLFWwindow* w, int button, int action, int mods) {
    Demo* d = demoOf(w);
    if (action == GLFW_RELEASE) {
        if (d->drag == Demo::Drag::Push || d->drag == Demo::Drag::Pull) d->releasePointer();
        if (d->drag == Demo::Drag::Obstacle && d->draggedObstacle >= 0) {
            const std::size_t k = static_cast<std::size_t>(d->draggedObstacle);
            d->runner->play([k](Solver& s) { s.releaseObstacle(k); });
            d->draggedObstacle = -1;
        }
        if (d->drag == Demo::Drag::Orbit && button == GLFW_MOUSE_BUTTON_LEFT) {
            double x = 0.0, y = 0.0;
            glfwGetCursorPos(w, &x, &y);
            if (!d->compare && std::abs(x - d->pressX) + std::abs(y - d->pressY) < 4.0) d->clickAt(x, y);
        }
        d->drag = Demo::Drag::None;
        return;
    }
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse) return;
    glfwGetCursorPos(w, &d->lastX, &d->lastY);
    if (d->compare) mods = 0;  // compare: the camera only (both runs see the same input: none)
    // Ctrl + drag: the mouse force (left pushes, right pulls); Shift + left drag: move an obstacle
    if (mods & GLFW_MOD_CONTROL) {
        d->drag = button == GLFW_MOUSE_BUTTON_LEFT ? Demo::Drag::Push : Demo::Drag::Pull;
        d->pointerAt(d->lastX, d->lastY);
        return;
    }
    if ((mods & GLFW_MOD_SHIFT) && button == GLFW_MOUSE_BUTTON_LEFT) {
        glm::vec3 hit(0.0f);
        const int k = pickObstacle(d->snap, d->cursorRay(d->lastX, d->lastY), d->draggable, hit);
        if (k >= 0) {
            d->drag = Demo::Drag::Obstacle;
            d->draggedObstacle = k;
            d->grabPoint = hit;
            d->grabOffset = hit - d->snap.solids[static_cast<std::size_t>(k)].position;
            return;
        }
    }
    d->drag = button == GLFW_MOUSE_BUTTON_LEFT ? Demo::Drag::Orbit : Demo::Drag::Pan;
    d->pressX = d->lastX;
    d->pressY = d->lastY;
}

void onCursor(GLFWwindow* w, double x, double y) {
    Demo* d = demoOf(w);
    const auto dx = static_cast<float>(x - d->lastX), dy = static_cast<float>(y - d->lastY);
    d->lastX = x;
    d->lastY = y;
    if (d->drag == Demo::Drag::Push || d->drag == Demo::Drag::Pull) d->pointerAt(x, y);
    if (d->drag == Demo::Drag::Obstacle) d->dragTo(x, y);
    if (d->drag == Demo::Drag::Orbit) d->camera.orbit(dx, dy);
    if (d->drag == Demo::Drag::Pan) {
        int fw = 0, fh = 0;
        glfwGetWindowSize(w, &fw, &fh);
        d->camera.pan(dx, dy, static_cast<float>(fh));
    }
}

void onScroll(GLFWwindow* w, double, double dy) {
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse) return;
    demoOf(w)->camera.zoom(static_cast<float>(dy));
}

}  // namespace

void installInput(GLFWwindow* window, Demo& d) {
    glfwSetWindowUserPointer(window, &d);
    glfwSetKeyCallback(window, onKey);
    glfwSetMouseButtonCallback(window, onMouseButton);
    glfwSetCursorPosCallback(window, onCursor);
    glfwSetScrollCallback(window, onScroll);
}

}  // namespace sph::app
