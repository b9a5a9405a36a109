#pragma once
// Perceptual colour maps for the particle colour quantity (plain data: the panel draws the legend
// from the same table the GPU samples).

#include <array>
#include <string_view>

#include <glm/vec3.hpp>

namespace sph::render {

enum class Colormap {
    Viridis,   ///< sequential (van der Walt & Smith 2015, matplotlib's default): speed, pressure
    CoolWarm,  ///< diverging (Moreland 2009, "Diverging color maps for scientific visualization"): density about rho0
};
inline constexpr std::array<Colormap, 2> kAllColormaps{Colormap::Viridis, Colormap::CoolWarm};

[[nodiscard]] std::string_view colormapName(Colormap m);
/// Colour at t in [0, 1] (clamped), linear interpolation between the table's 33 samples; sRGB in [0, 1].
[[nodiscard]] glm::vec3 sampleColormap(Colormap m, float t);

}  // namespace sph::render
