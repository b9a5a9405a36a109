#pragma once
// SPH smoothing kernels in 3D, each as a radial function of r = |x_i - x_j| (metres).
//
// Every kernel offers the same four functions so that the solver can be written once per kernel set:
//   W(r)        the kernel value (1/m^3); integrates to 1 over its support,
//   dW(r)       dW/dr (1/m^4); the gradient is dW(r) * (x_i - x_j) / r,
//   lap(r)      the true Laplacian W'' + (2/r) W' (1/m^5), the form the lecture's slide misprints,
//   support()   the radius beyond which the kernel is exactly zero.
// The lecture's slips (SEED_NOTES.md) are corrected here and proved in tests/sim/kernels_test.cpp.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

namespace sph {

/// Cubic B-spline (Monaghan & Lattanzio 1985, "A refined particle method for astrophysical problems"),
/// support 2h, normalisation 3/(2 pi h^3) as on the lecture's slide.
struct CubicSpline {
    float h;
    [[nodiscard]] float support() const { return 2.0f * h; }
    [[nodiscard]] float sigma() const { return 3.0f / (2.0f * std::numbers::pi_v<float> * h * h * h); }
    [[nodiscard]] float W(float r) const {
        const float q = r / h;
        if (q < 1.0f) return sigma() * (2.0f / 3.0f - q * q + 0.5f * q * q * q);
        if (q < 2.0f) { const float t = 2.0f - q; return sigma() * (t * t * t / 6.0f); }
        return 0.0f;
    }
    [[nodiscard]] float dW(float r) const {
        const float q = r / h;
        if (q < 1.0f) return sigma() / h * (-2.0f * q + 1.5f * q * q);
        if (q < 2.0f) { const float t = 2.0f - q; return sigma() / h * (-0.5f * t * t); }
        return 0.0f;
    }
    [[nodiscard]] float d2W(float r) const {
        const float q = r / h;
        if (q < 1.0f) return sigma() / (h * h) * (-2.0f + 3.0f * q);
        if (q < 2.0f) return sigma() / (h * h) * (2.0f - q);
        return 0.0f;
    }
    [[nodiscard]] float lap(float r) const {
        // At r = 0 the (2/r) W' term has the finite limit 2 W''(0) (W' ~ W''(0) r near the centre).
        if (r < 1e-6f * h) return 3.0f * d2W(0.0f);
        return d2W(r) + 2.0f / r * dW(r);
    }
};

/// Mueller et al. 2003, "Particle-based fluid simulation for interactive applications": poly6 (density).
struct Poly6 {
    float h;
    [[nodiscard]] float support() const { return h; }
    [[nodiscard]] float coef() const { return 315.0f / (64.0f * std::numbers::pi_v<float> * std::pow(h, 9.0f)); }
    [[nodiscard]] float W(float r) const { return r < h ? coef() * cube(h * h - r * r) : 0.0f; }
    /// The same value from r^2, which saves the square root in the density pass.
    [[nodiscard]] float W2(float r2) const { return r2 < h * h ? coef() * cube(h * h - r2) : 0.0f; }
    [[nodiscard]] float dW(float r) const { return r < h ? -6.0f * coef() * r * sq(h * h - r * r) : 0.0f; }
    [[nodiscard]] float lap(float r) const {
        if (r >= h) return 0.0f;
        const float u = h * h - r * r;
        return coef() * (24.0f * r * r * u - 18.0f * u * u);
    }
    static float sq(float x) { return x * x; }
    static float cube(float x) { return x * x * x; }
};

/// Mueller et al. 2003: spiky kernel, used for its gradient (pressure), which does not vanish at r = 0.
struct Spiky {
    float h;
    [[nodiscard]] float support() const { return h; }
    [[nodiscard]] float coef() const { return 15.0f / (std::numbers::pi_v<float> * std::pow(h, 6.0f)); }
    [[nodiscard]] float W(float r) const { return r < h ? coef() * (h - r) * (h - r) * (h - r) : 0.0f; }
    [[nodiscard]] float dW(float r) const { return r < h ? -3.0f * coef() * (h - r) * (h - r) : 0.0f; }
    [[nodiscard]] float lap(float r) const {
        if (r >= h) return 0.0f;
        if (r < 1e-6f * h) r = 1e-6f * h;  // the Laplacian is singular at 0; tests stay away from it
        return coef() * (6.0f * (h - r) - 6.0f * (h - r) * (h - r) / r);
    }
};

/// Mueller et al. 2003: the "viscosity" kernel, used for its Laplacian 45/(pi h^6) (h - r), positive
/// everywhere inside the support, so viscosity always damps velocity differences.
struct ViscosityKernel {
    float h;
    [[nodiscard]] float support() const { return h; }
    [[nodiscard]] float coef() const { return 15.0f / (2.0f * std::numbers::pi_v<float> * h * h * h); }
    [[nodiscard]] float W(float r) const {
        if (r >= h) return 0.0f;
        if (r < 1e-6f * h) r = 1e-6f * h;  // W diverges at 0 (like h/r); only its Laplacian is used
        const float q = r / h;
        return coef() * (-0.5f * q * q * q + q * q + 0.5f / q - 1.0f);
    }
    [[nodiscard]] float dW(float r) const {
        if (r >= h) return 0.0f;
        if (r < 1e-6f * h) r = 1e-6f * h;
        const float q = r / h;
        return coef() / h * (-1.5f * q * q + 2.0f * q - 0.5f / (q * q));
    }
    [[nodiscard]] float lap(float r) const {
        return r < h ? 45.0f / (std::numbers::pi_v<float> * std::pow(h, 6.0f)) * (h - r) : 0.0f;
    }
};

/// Gaussian, normalisation 1/(pi^(3/2) h^3) (the slide prints pi^(1/3)). Not compactly supported:
/// the solver truncates it at 3h, where the missing mass is 0.05 % (tests/sim/kernels_test.cpp).
struct Gaussian {
    float h;
    [[nodiscard]] float support() const { return 3.0f * h; }
    [[nodiscard]] float sigma() const { return 1.0f / (std::pow(std::numbers::pi_v<float>, 1.5f) * h * h * h); }
    [[nodiscard]] float W(float r) const { return r < support() ? sigma() * std::exp(-(r * r) / (h * h)) : 0.0f; }
    [[nodiscard]] float dW(float r) const { return r < support() ? -2.0f * r / (h * h) * W(r) : 0.0f; }
    [[nodiscard]] float lap(float r) const {
        return r < support() ? (4.0f * r * r / (h * h * h * h) - 6.0f / (h * h)) * W(r) : 0.0f;
    }
};

/// The kernel families a scene can name (`solver.kernel`).
enum class KernelKind { CubicSpline, Muller, Gaussian };

[[nodiscard]] std::string_view kernelName(KernelKind kind);
/// Support radius (metres) of the kernel set for smoothing length h.
[[nodiscard]] float kernelSupport(KernelKind kind, float h);
/// The supports a particle set can use, in spacings: below 1.2 a particle has (almost) no neighbours and
/// the pressure solvers throw it about; above 12 a step costs thousands of pairs per particle. Scene files
/// are checked against it, and the panel keeps a live h inside it (keepSupportValid).
inline constexpr float kMinSupportSpacings = 1.2f, kMaxSupportSpacings = 12.0f;

/// The three functions the solver needs from a kernel family, with their constants precomputed and
/// written branch-free so that the neighbour loops vectorise (tests check them against the plain
/// kernels above):
///   density(r2)  W for the density sum, from r^2,
///   gradient(r)  dW/dr for the pressure force,
///   viscLap(r)   a positive "Laplacian" weight L(r) >= 0 for viscosity, sum_j V_j (v_j - v_i) L(r_ij).
/// Each returns 0 outside the support. For the cubic spline and the Gaussian, whose true Laplacian
/// changes sign (anti-diffusive near the centre), L(r) = -2 W'(r) r / (r^2 + 0.01 h^2) is the
/// Brookshaw 1985 / Morris et al. 1997 form ("Modeling low Reynolds number incompressible flows using
/// SPH"); Mueller's set uses its viscosity kernel's Laplacian.
struct CubicSplineSet {
    float h, invH, sigma, sigmaH, eta2;
    explicit CubicSplineSet(float h_)
        : h(h_), invH(1.0f / h_), sigma(CubicSpline{h_}.sigma()), sigmaH(CubicSpline{h_}.sigma() / h_), eta2(0.01f * h_ * h_) {}
    [[nodiscard]] float support() const { return 2.0f * h; }
    [[nodiscard]] float density(float r2) const {
        const float q = std::sqrt(r2) * invH;
        const float t = std::max(2.0f - q, 0.0f);
        const float inner = 2.0f / 3.0f - q * q + 0.5f * q * q * q;
        return sigma * (q < 1.0f ? inner : t * t * t * (1.0f / 6.0f));
    }
    [[nodiscard]] float gradient(float r) const {
        const float q = r * invH;
        const float t = std::max(2.0f - q, 0.0f);
        return sigmaH * (q < 1.0f ? q * (1.5f * q - 2.0f) : -0.5f * t * t);
    }
    [[nodiscard]] float viscLap(float r) const { return -2.0f * gradient(r) * r / (r * r + eta2); }
    /// Where |dW/dr| peaks (q = 2/3); closer than this the spline's push weakens.
    [[nodiscard]] float gradientPeak() const { return 2.0f * h / 3.0f; }
};

struct MullerSet {
    float h, h2, poly6, spiky3, visc;
    explicit MullerSet(float h_)
        : h(h_), h2(h_ * h_), poly6(Poly6{h_}.coef()), spiky3(3.0f * Spiky{h_}.coef()),
          visc(45.0f / (std::numbers::pi_v<float> * std::pow(h_, 6.0f))) {}
    [[nodiscard]] float support() const { return h; }
    [[nodiscard]] float density(float r2) const {
        const float u = r2 < h2 ? h2 - r2 : 0.0f;
        return poly6 * u * u * u;
    }
    [[nodiscard]] float gradient(float r) const {
        const float t = std::max(h - r, 0.0f);
        return -spiky3 * t * t;
    }
    [[nodiscard]] float viscLap(float r) const { return visc * std::max(h - r, 0.0f); }
    [[nodiscard]] float gradientPeak() const { return 0.0f; }  // the spiky gradient grows all the way in
};

struct GaussianSet {
    float h, invH2, sigma, cut2, eta2;
    explicit GaussianSet(float h_)
        : h(h_), invH2(1.0f / (h_ * h_)), sigma(Gaussian{h_}.sigma()), cut2(9.0f * h_ * h_), eta2(0.01f * h_ * h_) {}
    [[nodiscard]] float support() const { return 3.0f * h; }
    [[nodiscard]] float density(float r2) const { return r2 < cut2 ? sigma * std::exp(-r2 * invH2) : 0.0f; }
    [[nodiscard]] float gradient(float r) const { return r * r < cut2 ? -2.0f * r * invH2 * sigma * std::exp(-r * r * invH2) : 0.0f; }
    [[nodiscard]] float viscLap(float r) const { return -2.0f * gradient(r) * r / (r * r + eta2); }
    [[nodiscard]] float gradientPeak() const { return h * 0.70710678f; }
};

}  // namespace sph
