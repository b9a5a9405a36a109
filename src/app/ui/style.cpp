// The demo's Dear ImGui look: DejaVu Sans from Debian's fonts-dejavu-core when present, the dark theme
// with rounded frames, scaled to the display.
#include "app/ui/style.hpp"

#include <filesystem>

#include <imgui.h>

namespace sph::app {

void setupImGuiStyle(float scale) {
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // the layout is the program's, not a file in the working folder
    const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    if (std::filesystem::exists(font)) io.Fonts->AddFontFromFileTTF(font, 15.0f * scale);
    ImGui::StyleColorsDark();
    ImGuiStyle& st = ImGui::GetStyle();
    st.WindowRounding = 6.0f;
    st.FrameRounding = 3.0f;
    st.GrabRounding = 3.0f;
    st.WindowBorderSize = 0.0f;
    st.Colors[ImGuiCol_WindowBg].w = 0.88f;
    st.ScaleAllSizes(scale);
}

void sectionHeader(const char* text) {
    ImGui::Spacing();
    ImGui::TextColored(ImVec4(0.55f, 0.78f, 1.0f, 1.0f), "%s", text);
    ImGui::Separator();
}

}  // namespace sph::app
