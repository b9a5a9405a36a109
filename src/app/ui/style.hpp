#pragma once
// The demo's Dear ImGui style.

namespace sph::app {

/// The ImGui style and font the demo uses (DejaVu Sans from Debian's fonts-dejavu-core when present).
void setupImGuiStyle(float scale);
/// A section's title line in the panel.
void sectionHeader(const char* text);

}  // namespace sph::app
