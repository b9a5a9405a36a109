// The accuracy study's effect sweeps (study_internal.hpp): what surface tension's and the viscosity's
// accuracy costs. Surface tension: a free drop's mode-2 frequency against Rayleigh's as the spacing
// shrinks (R = 0.1 m from 5 to 10 spacings and more). Viscosity: a shear wave's decay against nu k^2
// with the explicit method (its step limit h^2 / (8 nu) shrinks as mu grows) and the implicit one (a
// CG solve a step, any dt) from water-like to honey-like mu.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "app/batch/study_internal.hpp"
#include "sim/validation/capillary.hpp"

namespace sph::app {

namespace {

constexpr float kDropRadius = 0.1f, kDropSigma = 6.0f, kDropMu = 0.05f;

void rayleighSweep(const StudyPlan& plan, const RowSink& add) {
    for (double sp : plan.rayleighSpacings) {
        const Stopwatch t;
        const RayleighRun r = rayleighDrop(
            {.method = "pbf", .sigma = kDropSigma, .mu = kDropMu, .radius = kDropRadius, .spacing = static_cast<float>(sp), .seconds = plan.rayleighS});
        StudyRow row;
        row.study = "surface_tension";
        row.scene = "zero-g drop, R = 0.1 m, sigma = 6 N/m (pbf)";
        row.parameter = "particles.spacing";
        row.value = studyNumber(sp);
        row.errorName = "Rayleigh frequency error";
        row.error = r.omega > 0.0 ? 100.0 * std::abs(r.omega / r.theoryOmega - 1.0) : 100.0;  // no oscillation measured: all wrong
        row.msPerSimS = t.wallMs() / plan.rayleighS;
        row.cpuMsPerSimS = t.cpuMs() / plan.rayleighS;
        row.steps = r.steps;
        row.particles = r.particles;
        row.stable = r.failure.empty() && r.crossings >= 3;
        row.method = "pbf";
        add(row);
    }
}

void viscositySweep(const StudyPlan& plan, const RowSink& add) {
    const double k = 2.0 * std::numbers::pi / 0.2;  // the shear wave's wavenumber (capillary.hpp)
    for (double mu : plan.viscosityMus) {
        // one e-folding of the wave (nu k^2 t = 1), at most 0.5 s and at least one frame of 1/120 s
        const double seconds = std::clamp(1.0 / (mu / 1000.0 * k * k), 1.0 / 120.0, 0.5);
        for (const char* method : {"explicit", "implicit"}) {
            const Stopwatch t;
            const ShearWaveRun w = shearWave(method, static_cast<float>(mu), seconds);
            StudyRow row;
            row.study = "viscosity";
            row.scene = "shear wave (6,000 particles, wcsph)";
            row.parameter = "solver.mu";
            row.value = studyNumber(mu);
            row.method = method;
            row.errorName = "decay-rate error";
            row.error = w.failure.empty() ? 100.0 * std::abs(w.rate / w.analytic - 1.0) : 100.0;
            const double sim = w.seconds > 0.0 ? w.seconds : seconds;
            row.msPerSimS = t.wallMs() / sim;
            row.cpuMsPerSimS = t.cpuMs() / sim;
            row.steps = w.steps;
            row.particles = w.particles;
            row.stable = w.failure.empty();
            add(row);
        }
    }
}

}  // namespace

void effectSweeps(const StudyPlan& plan, const RowSink& add) {
    rayleighSweep(plan, add);
    viscositySweep(plan, add);
}

}  // namespace sph::app
