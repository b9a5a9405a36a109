// Kernels: normalisation, derivatives, support and symmetry, checked numerically, including the two
// slips on the lecture's slides (SEED_NOTES.md).
#include <cmath>
#include <functional>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/kernels.hpp"

using namespace sph;

namespace {

constexpr float kH = 0.055f;  // the lecture's smoothing length

/// int_0^R 4 pi r^2 f(r) dr by composite Simpson in double (the kernels are piecewise polynomials,
/// so 20000 intervals leave a quadrature error far below the 0.5 % asked).
double radialIntegral(const std::function<double(double)>& f, double R, int n = 20000) {
    const double dr = R / n;
    double s = 0.0;
    for (int i = 0; i <= n; ++i) {
        const double r = i * dr;
        const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        s += w * 4.0 * std::numbers::pi * r * r * f(r);
    }
    return s * dr / 3.0;
}

}  // namespace

TEST(Kernels, EachKernelIntegratesToOneWithinHalfAPercent) {
    // The tolerance is 0.5 %; these are exact up to quadrature and float rounding (~1e-6).
    EXPECT_NEAR(radialIntegral([](double r) { return CubicSpline{kH}.W(static_cast<float>(r)); }, 2 * kH), 1.0, 5e-3);
    EXPECT_NEAR(radialIntegral([](double r) { return Poly6{kH}.W(static_cast<float>(r)); }, kH), 1.0, 5e-3);
    EXPECT_NEAR(radialIntegral([](double r) { return Spiky{kH}.W(static_cast<float>(r)); }, kH), 1.0, 5e-3);
    EXPECT_NEAR(radialIntegral([](double r) { return r == 0.0 ? 0.0 : ViscosityKernel{kH}.W(static_cast<float>(r)); }, kH), 1.0, 5e-3);
    EXPECT_NEAR(radialIntegral([](double r) { return Gaussian{kH}.W(static_cast<float>(r)); }, 3 * kH), 1.0, 5e-3);
}

TEST(Kernels, TruncatedGaussianMissesUnderATenthOfAPercent) {
    // The solver truncates the Gaussian at 3h: the mass beyond is erfc(3) + (6/sqrt(pi)) e^-9 = 0.05 %.
    const double inside = radialIntegral([](double r) { return Gaussian{kH}.W(static_cast<float>(r)); }, 3 * kH);
    EXPECT_GT(inside, 0.999);
    EXPECT_LT(inside, 1.0);
}

TEST(Kernels, SlideGaussianNormalisationWithPiToTheOneThirdIsWrong) {
    // The slide prints 1/(pi^(1/3) h^3); the 3-D normalisation is 1/(pi^(3/2) h^3). With the slide's
    // constant the kernel integrates to pi^(3/2) / pi^(1/3) = 4.0, not 1.
    const double slide = radialIntegral([](double r) {
        return 1.0 / (std::cbrt(std::numbers::pi) * kH * kH * kH) * std::exp(-(r * r) / (kH * kH));
    }, 8 * kH);
    EXPECT_NEAR(slide, std::pow(std::numbers::pi, 1.5) / std::cbrt(std::numbers::pi), 1e-3);
    EXPECT_GT(std::abs(slide - 1.0), 2.0);
}

namespace {

template <class K>
void expectGradientMatchesFiniteDifference(const K& k, float rMax, std::initializer_list<float> kinks = {}) {
    // Central differences in double around float evaluations: step 1e-4 h, so truncation ~1e-8 and
    // float rounding ~1e-7 / 1e-4 = 1e-3 relative; tolerance 1 % of the kernel's gradient scale.
    double scale = 0.0;
    for (int i = 1; i < 100; ++i) scale = std::max(scale, std::abs(static_cast<double>(k.dW(rMax * i / 100.0f))));
    for (int i = 1; i < 100; ++i) {
        const float r = rMax * static_cast<float>(i) / 100.0f;
        bool nearKink = false;
        for (float q : kinks) nearKink = nearKink || std::abs(r - q) < 2e-3f * kH;
        if (nearKink) continue;
        const float d = 1e-4f * kH;
        const double fd = (static_cast<double>(k.W(r + d)) - k.W(r - d)) / (2.0 * d);
        EXPECT_NEAR(k.dW(r), fd, 1e-2 * scale) << "r = " << r;
    }
}

template <class K>
void expectLaplacianMatchesFiniteDifference(const K& k, float rMin, float rMax, std::initializer_list<float> kinks = {}) {
    // 7-point stencil of the 3-D field W(|x|) at x = (r, 0, 0) vs lap(r) = W'' + 2 W' / r.
    double scale = 0.0;
    for (int i = 1; i < 100; ++i) scale = std::max(scale, std::abs(static_cast<double>(k.lap(rMax * i / 100.0f))));
    for (int i = 1; i < 50; ++i) {
        const float r = rMin + (rMax - rMin) * static_cast<float>(i) / 50.0f;
        bool nearKink = false;
        for (float q : kinks) nearKink = nearKink || std::abs(r - q) < 0.05f * kH;
        if (nearKink) continue;
        const double d = 5e-3 * kH;
        const auto W3 = [&](double x, double y, double z) { return static_cast<double>(k.W(static_cast<float>(std::sqrt(x * x + y * y + z * z)))); };
        const double fd = (W3(r + d, 0, 0) + W3(r - d, 0, 0) + W3(r, d, 0) + W3(r, -d, 0) + W3(r, 0, d) + W3(r, 0, -d) - 6 * W3(r, 0, 0)) / (d * d);
        EXPECT_NEAR(k.lap(r), fd, 2e-2 * scale) << "r = " << r;
    }
}

}  // namespace

TEST(Kernels, GradientsMatchFiniteDifferences) {
    expectGradientMatchesFiniteDifference(CubicSpline{kH}, 2.2f * kH, {kH, 2 * kH});
    expectGradientMatchesFiniteDifference(Poly6{kH}, 1.1f * kH, {kH});
    expectGradientMatchesFiniteDifference(Spiky{kH}, 1.1f * kH, {kH});
    expectGradientMatchesFiniteDifference(Gaussian{kH}, 2.9f * kH);
}

TEST(Kernels, LaplaciansMatchFiniteDifferencesOfTheThreeDimensionalField) {
    expectLaplacianMatchesFiniteDifference(CubicSpline{kH}, 0.05f * kH, 1.95f * kH, {kH});
    expectLaplacianMatchesFiniteDifference(Poly6{kH}, 0.05f * kH, 0.95f * kH);
    expectLaplacianMatchesFiniteDifference(Spiky{kH}, 0.2f * kH, 0.95f * kH);
    expectLaplacianMatchesFiniteDifference(Gaussian{kH}, 0.05f * kH, 2.9f * kH);
    expectLaplacianMatchesFiniteDifference(ViscosityKernel{kH}, 0.4f * kH, 0.95f * kH);  // W ~ h/(2r): the stencil needs r >> d
}

TEST(Kernels, SlideLaplacianWithoutOneOverRDisagreesWithFiniteDifferences) {
    // Slide: lap W = W_qq / h^2 + (2 / h) W_q. Correct: W'' + (2 / r) W'. With W_q = h W' the slide's
    // second term is 2 W', which equals 2 W' / r only at r = 1 m; at r = h/2 they differ by 1/r = 36x.
    const CubicSpline k{kH};
    const float r = 0.5f * kH;
    const double slide = k.d2W(r) + 2.0 * k.dW(r);
    EXPECT_GT(std::abs(slide - k.lap(r)), 0.5 * std::abs(k.lap(r)));
}

TEST(Kernels, SupportIsCompactAndContinuousAtItsEdge) {
    const CubicSpline c{kH};
    const Poly6 p{kH};
    const Spiky s{kH};
    for (float f : {1.0f, 1.01f, 2.0f, 10.0f}) {
        EXPECT_EQ(c.W(f * c.support()), 0.0f);
        EXPECT_EQ(c.dW(f * c.support()), 0.0f);
        EXPECT_EQ(p.W(f * p.support()), 0.0f);
        EXPECT_EQ(s.dW(f * s.support()), 0.0f);
        EXPECT_EQ(CubicSplineSet(kH).density(f * f * c.support() * c.support()), 0.0f);
        EXPECT_EQ(MullerSet(kH).density(f * f * kH * kH), 0.0f);
        EXPECT_EQ(MullerSet(kH).gradient(f * kH), 0.0f);
        EXPECT_EQ(MullerSet(kH).viscLap(f * kH), 0.0f);
    }
    // Continuity: just inside the edge the value is tiny compared with the peak.
    EXPECT_LT(c.W(0.999f * c.support()), 1e-6f * c.W(0.0f));
    EXPECT_LT(p.W(0.999f * kH), 1e-6f * p.W(0.0f));
}

TEST(Kernels, GradientIsAntisymmetricBetweenAPair) {
    // grad_i W(x_i - x_j) = dW(r) (x_i - x_j) / r = -grad_j W(x_j - x_i), exactly in float.
    const CubicSplineSet k(kH);
    const float d[3] = {0.013f, -0.021f, 0.007f};
    const float r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (float c : d) EXPECT_EQ(k.gradient(r) * c / r, -(k.gradient(r) * -c / r));
    EXPECT_GT(CubicSpline{kH}.W(r), 0.0f);
}

TEST(Kernels, FastSetsAgreeWithTheReferenceKernels) {
    const CubicSplineSet cs(kH);
    const MullerSet ms(kH);
    const GaussianSet gs(kH);
    for (int i = 0; i < 230; ++i) {
        const float r = kH * static_cast<float>(i) / 100.0f;
        EXPECT_NEAR(cs.density(r * r), CubicSpline{kH}.W(r), 1e-4f * CubicSpline{kH}.W(0.0f));
        EXPECT_NEAR(cs.gradient(r), CubicSpline{kH}.dW(r), 1e-4f * std::abs(CubicSpline{kH}.dW(2.0f * kH / 3.0f)));
        EXPECT_NEAR(ms.density(r * r), Poly6{kH}.W(r), 1e-4f * Poly6{kH}.W(0.0f));
        EXPECT_NEAR(ms.gradient(r), Spiky{kH}.dW(r), 1e-4f * std::abs(Spiky{kH}.dW(0.0f)));
        EXPECT_NEAR(ms.viscLap(r), ViscosityKernel{kH}.lap(r), 1e-4f * ViscosityKernel{kH}.lap(0.0f));
        EXPECT_NEAR(gs.density(r * r), Gaussian{kH}.W(r), 1e-4f * Gaussian{kH}.W(0.0f));
    }
}

namespace {

/// sum_j V (A_j - A_i) L(r_ij) over a cubic lattice around the origin, for A = x^2 + 2 y^2 + 3 z^2.
template <class K>
double latticeViscousLaplacian(const K& k, float spacing) {
    const int n = static_cast<int>(std::ceil(k.support() / spacing)) + 1;
    const double V = static_cast<double>(spacing) * spacing * spacing;
    double sum = 0.0;
    for (int z = -n; z <= n; ++z)
        for (int y = -n; y <= n; ++y)
            for (int x = -n; x <= n; ++x) {
                const double px = x * spacing, py = y * spacing, pz = z * spacing;
                const double r = std::sqrt(px * px + py * py + pz * pz);
                if (r == 0.0 || r >= k.support()) continue;
                const double A = px * px + 2 * py * py + 3 * pz * pz;  // A_i = 0 at the origin
                sum += V * A * k.viscLap(static_cast<float>(r));
            }
    return sum;
}

}  // namespace

TEST(Kernels, ViscosityLaplaciansRecoverTheLaplacianOfAQuadraticField) {
    // lap(x^2 + 2y^2 + 3z^2) = 12. Both operators are second-order consistent in the continuum; on the
    // lattice the sum has a discretisation error of a few percent at these h / spacing ratios.
    // Tolerance 10 %: a missing factor (2, or the 1/r of the slide) would be off by 50 % or more.
    EXPECT_NEAR(latticeViscousLaplacian(CubicSplineSet(0.012f), 0.01f), 12.0, 1.2);
    EXPECT_NEAR(latticeViscousLaplacian(CubicSplineSet(0.055f), 0.018f), 12.0, 1.2);
    EXPECT_NEAR(latticeViscousLaplacian(MullerSet(0.055f), 0.018f), 12.0, 1.2);
}
