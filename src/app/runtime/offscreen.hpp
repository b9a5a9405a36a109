#pragma once
// A headless drawing session, shared by headless runs and `sphdemo compare`: an EGL context (no display,
// no window) and, when asked, Dear ImGui on its OpenGL3 backend for the panel, labels and the inspector
// drawn into the frames. Started before any file is written, so a machine without EGL leaves nothing.

#include <memory>
#include <string>

#include <imgui.h>

#include "app/runtime/egl_context.hpp"

namespace sph::app {

class OffscreenSession {
public:
    OffscreenSession() = default;
    ~OffscreenSession();
    OffscreenSession(const OffscreenSession&) = delete;
    OffscreenSession& operator=(const OffscreenSession&) = delete;

    /// Creates the context (and ImGui with the demo's style at `fontScale`). "" on success, else a
    /// one-line reason.
    [[nodiscard]] std::string start(bool imgui, float fontScale);
    [[nodiscard]] bool hasImGui() const { return imgui_; }

    /// One ImGui frame of what `draw` draws, over what the bound framebuffer holds (width x height).
    /// `first`: the first frame, drawn twice, because ImGui sizes a new window's contents in the frame
    /// before it draws it.
    template <class F>
    void imguiFrame(int width, int height, double dt, bool first, F&& draw) const {
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
        io.DeltaTime = static_cast<float>(dt);
        for (int pass = first ? 0 : 1; pass < 2; ++pass) {
            newFrame();
            draw();
            ImGui::Render();
        }
        renderDrawData();
    }

private:
    static void newFrame();
    static void renderDrawData();
    std::unique_ptr<EglContext> egl_;
    bool imgui_ = false;
};

}  // namespace sph::app
