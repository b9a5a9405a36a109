// The pressure effect's registry entry, the factory of the pressure solvers, and what the solvers share:
// the incompressible solvers' CFL step, the lattice constant their denominators are measured against,
// and an order-independent sum for their convergence tests.
#include "sim/pressure/pressure_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/pressure/pair_gradients.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::stages {

std::unique_ptr<PressureSolver> makePressureSolver(PressureMethod m) {
    switch (m) {
        case PressureMethod::Dfsph: return makeDfsphPressure();
        case PressureMethod::Pbf: return makePbfPressure();
        case PressureMethod::Wcsph: break;
    }
    return makeWcsphPressure();
}

float displacementStep(float lambda, float spacing, float vmax, float amax) {
    // The positive root of amax dt^2 + vmax dt - lambda d = 0 (written so it has no cancellation).
    const float L = lambda * spacing;
    const float disc = std::sqrt(vmax * vmax + 4.0f * amax * L);
    const float denom = vmax + disc;
    return denom > 0.0f ? 2.0f * L / denom : std::numeric_limits<float>::infinity();
}

double latticeGradientSquareSum(KernelKind kernel, float h, float spacing) {
    double sum = 0.0;
    withKernel(kernel, h, [&](const auto& k) {
        forEachLatticeNeighbor(k.support(), spacing, [&](int, int, int, double r) {
            const double g = k.gradient(std::max(static_cast<float>(r), k.gradientPeak()));  // as the solvers use it
            sum += g * g;
        });
    });
    return sum;
}

double jacobiSpectralRadius(KernelKind kernel, float h, float spacing) {
    struct Term {
        double x, y, z, gx, gy, gz;
    };
    std::vector<Term> terms;
    double norm = 0.0;
    withKernel(kernel, h, [&](const auto& k) {
        forEachLatticeNeighbor(k.support(), spacing, [&](int x, int y, int z, double r) {
            const double f = k.gradient(std::max(static_cast<float>(r), k.gradientPeak())) / r;
            terms.push_back({double(x), double(y), double(z), f * x * spacing, f * y * spacing, f * z * spacing});
            norm += f * f * r * r;
        });
    });
    if (norm <= 0.0) return 1.0;
    // The lattice is symmetric under axis permutations and sign flips: wave vectors with
    // pi >= kx >= ky >= kz >= 0 (in units of 1/spacing) cover every mode.
    constexpr int kSteps = 16;
    double best = 0.0;
    for (int a = 0; a <= kSteps; ++a)
        for (int b = 0; b <= a; ++b)
            for (int c = 0; c <= b; ++c) {
                const double kx = M_PI * a / kSteps, ky = M_PI * b / kSteps, kz = M_PI * c / kSteps;
                double sx = 0.0, sy = 0.0, sz = 0.0;
                for (const Term& t : terms) {
                    const double s = std::sin(kx * t.x + ky * t.y + kz * t.z);
                    sx += s * t.gx;
                    sy += s * t.gy;
                    sz += s * t.gz;
                }
                best = std::max(best, (sx * sx + sy * sy + sz * sz) / norm);
            }
    return best;
}

float jacobiRelaxation(KernelKind kernel, float h, float spacing) {
    return static_cast<float>(std::min(1.0, kJacobiTarget / std::max(jacobiSpectralRadius(kernel, h, spacing), 1e-9)));
}

const RestLattice& RestLattice::of(const SolverParams& p, float support) {
    if (!(p.kernel == kernel_ && p.h == h_ && p.spacing == spacing_)) {
        kernel_ = p.kernel;
        h_ = p.h;
        spacing_ = p.spacing;
        relaxation = jacobiRelaxation(p.kernel, p.h, p.spacing);
        gradientSquareSum = latticeGradientSquareSum(p.kernel, p.h, p.spacing);
        neighbors = latticeNeighborCount(support, p.spacing);
    }
    return *this;
}

double orderedSum(const std::vector<float>& a, std::size_t n) {
    constexpr std::size_t kBlock = 4096;
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    std::vector<double> partial(blocks, 0.0);
    par::forEach(blocks, par::Split::Even, 0, [=, &a, &partial](std::size_t b) {
        double s = 0.0;
        const std::size_t e = std::min(n, (b + 1) * kBlock);
        for (std::size_t i = b * kBlock; i < e; ++i) s += a[i];
        partial[b] = s;
    });
    double s = 0.0;
    for (double p : partial) s += p;
    return s;
}

}  // namespace sph::stages

namespace sph::effects {

EffectInfo pressureEffect() {
    EffectInfo e;
    e.name = "pressure";
    e.summary = "incompressibility, bought by the pressure solver (solver.method: wcsph, dfsph or pbf)";
    e.kind = EffectKind::Pressure;
    e.needs = {.neighbors = true, .density = true};
    e.colour = {0.30f, 0.65f, 1.00f};
    return e;
}

}  // namespace sph::effects
