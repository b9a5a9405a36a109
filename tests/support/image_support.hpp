#pragma once
// PNG images for the render tests: load, compare within a tolerance, read pixels.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace sph::test {

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // rows top to bottom
    [[nodiscard]] bool empty() const { return rgb.empty(); }
    [[nodiscard]] glm::ivec3 at(int x, int y) const {
        const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
        return {rgb[i], rgb[i + 1], rgb[i + 2]};
    }
};

/// Empty image if the file is missing or not a PNG.
Image loadPng(const std::filesystem::path& file);

struct ImageDiff {
    double meanAbs = 0.0;        ///< mean |a - b| over all channels, in 0..255
    double shareDiffering = 0.0; ///< share of pixels whose largest channel difference exceeds the threshold
};
ImageDiff compareImages(const Image& a, const Image& b, int threshold);
/// The w x h part of `a` whose top-left pixel is (x, y) (clipped to the image).
Image crop(const Image& a, int x, int y, int w, int h);

/// Water-coloured (blue) sphere pixel, as opposed to the neutral grey background, floor and box lines.
inline bool isWaterPixel(glm::ivec3 c) { return c.z > c.x + 40 && c.z > c.y + 10; }

}  // namespace sph::test
