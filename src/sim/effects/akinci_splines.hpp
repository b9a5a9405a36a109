#pragma once
// Akinci, Akinci & Teschner 2013's cohesion spline C(r) and adhesion spline A(r) for support H: the
// surface-tension effect's pair forces (surface_tension.cpp) and the kernel view's plots of them.

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sph::effects {

/// sigma (N/m) per unit of the paper's gamma rho0^2 H^2, measured from Rayleigh's mode-2 frequency of a
/// free drop (docs/method.md; checked by the surface-tension tests and the validation page).
inline constexpr float kSigmaPerGamma = 0.0118f;

/// The paper's coefficient gamma for a surface tension sigma (N/m), rest density rho0 and support H.
[[nodiscard]] inline float akinciGamma(float sigma, float rho0, float support) {
    return sigma / (kSigmaPerGamma * rho0 * rho0 * support * support);
}

struct AkinciSplines {
    float H, c, h6, a;
    explicit AkinciSplines(float support)
        : H(support), c(32.0f / (std::numbers::pi_v<float> * std::pow(support, 9.0f))), h6(std::pow(support, 6.0f) / 64.0f),
          a(0.007f / std::pow(support, 3.25f)) {}
    /// C(r) = c (H - r)^3 r^3 for H/2 < r <= H, c (2 (H - r)^3 r^3 - H^6/64) below: repulsive (< 0)
    /// below about 0.27 H, attractive above, 0 outside (1/m^9 x m^6 = 1/m^3).
    [[nodiscard]] float cohesion(float r) const {
        const float t = (H - r) * r;
        const float t3 = t * t * t;
        if (r > H) return 0.0f;
        return 2.0f * r > H ? c * t3 : c * (2.0f * t3 - h6);
    }
    /// A(r) = a (-4 r^2 / H + 6 r - 2 H)^(1/4) for H/2 < r <= H, else 0: attraction only, toward the wall.
    [[nodiscard]] float adhesion(float r) const {
        if (2.0f * r <= H || r > H) return 0.0f;
        return a * std::sqrt(std::sqrt(std::max(-4.0f * r * r / H + 6.0f * r - 2.0f * H, 0.0f)));
    }
};

}  // namespace sph::effects
