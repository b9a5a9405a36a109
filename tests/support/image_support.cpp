#include "support/image_support.hpp"

#include <algorithm>
#include <cstdlib>

#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb/stb_image.h>

namespace sph::test {

Image loadPng(const std::filesystem::path& file) {
    Image img;
    int channels = 0;
    unsigned char* data = stbi_load(file.c_str(), &img.width, &img.height, &channels, 3);
    if (!data) return {};
    img.rgb.assign(data, data + 3 * static_cast<std::size_t>(img.width) * img.height);
    stbi_image_free(data);
    return img;
}

ImageDiff compareImages(const Image& a, const Image& b, int threshold) {
    ImageDiff d;
    if (a.width != b.width || a.height != b.height || a.empty()) {
        d.meanAbs = 255.0;
        d.shareDiffering = 1.0;
        return d;
    }
    double sum = 0.0;
    std::size_t differing = 0;
    const std::size_t pixels = static_cast<std::size_t>(a.width) * a.height;
    for (std::size_t p = 0; p < pixels; ++p) {
        int worst = 0;
        for (int c = 0; c < 3; ++c) {
            const int diff = std::abs(int(a.rgb[3 * p + c]) - int(b.rgb[3 * p + c]));
            sum += diff;
            worst = std::max(worst, diff);
        }
        if (worst > threshold) ++differing;
    }
    d.meanAbs = sum / (3.0 * pixels);
    d.shareDiffering = static_cast<double>(differing) / pixels;
    return d;
}

Image crop(const Image& a, int x, int y, int w, int h) {
    Image c;
    x = std::clamp(x, 0, a.width);
    y = std::clamp(y, 0, a.height);
    c.width = std::clamp(w, 0, a.width - x);
    c.height = std::clamp(h, 0, a.height - y);
    c.rgb.resize(3 * static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height));
    for (int r = 0; r < c.height; ++r)
        std::copy_n(a.rgb.data() + 3 * (static_cast<std::size_t>(y + r) * a.width + x), 3 * static_cast<std::size_t>(c.width),
                    c.rgb.data() + 3 * static_cast<std::size_t>(r) * c.width);
    return c;
}

}  // namespace sph::test
