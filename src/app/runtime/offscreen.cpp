#include "app/runtime/offscreen.hpp"

#include <backends/imgui_impl_opengl3.h>

#include "app/ui/style.hpp"

namespace sph::app {

OffscreenSession::~OffscreenSession() {
    if (imgui_) {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui::DestroyContext();
    }
}

std::string OffscreenSession::start(bool imgui, float fontScale) {
    std::string err;
    egl_ = EglContext::create(err);
    if (!egl_) return err;
    if (!imgui) return "";
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    setupImGuiStyle(fontScale);
    if (!ImGui_ImplOpenGL3_Init("#version 330")) {
        ImGui::DestroyContext();
        return "the ImGui OpenGL3 backend did not start";
    }
    imgui_ = true;
    return "";
}

void OffscreenSession::newFrame() {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
}

void OffscreenSession::renderDrawData() { ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData()); }

}  // namespace sph::app
