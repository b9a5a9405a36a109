#include "render/half_float.hpp"

#include <glm/gtc/packing.hpp>
#if defined(__F16C__)
#include <immintrin.h>
#endif

namespace sph::render {

void packHalfPositions(std::span<const glm::vec3> positions, glm::vec3 offset, std::vector<std::uint16_t>& out) {
    const std::size_t n = positions.size();
    out.resize(4 * n);
    std::size_t i = 0;
#if defined(__F16C__)
    // Two particles per 8-float register: (x0 y0 z0 0 x1 y1 z1 0) -> 8 halves.
    const __m256 off = _mm256_setr_ps(offset.x, offset.y, offset.z, 0.0f, offset.x, offset.y, offset.z, 0.0f);
    for (; i + 2 <= n; i += 2) {
        const glm::vec3& a = positions[i];
        const glm::vec3& b = positions[i + 1];
        const __m256 v = _mm256_sub_ps(_mm256_setr_ps(a.x, a.y, a.z, 0.0f, b.x, b.y, b.z, 0.0f), off);
        const __m128i h = _mm256_cvtps_ph(v, _MM_FROUND_TO_NEAREST_INT);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out.data() + 4 * i), h);
    }
#endif
    for (; i < n; ++i) {
        const glm::vec3 d = positions[i] - offset;
        out[4 * i + 0] = glm::packHalf1x16(d.x);
        out[4 * i + 1] = glm::packHalf1x16(d.y);
        out[4 * i + 2] = glm::packHalf1x16(d.z);
        out[4 * i + 3] = 0;
    }
}

float halfToFloat(std::uint16_t h) { return glm::unpackHalf1x16(h); }

}  // namespace sph::render
