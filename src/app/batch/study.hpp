#pragma once
// `sphdemo study accuracy`: what each bit of accuracy costs in time. Sweeps one knob at a time on a
// reference scene, measures an error against an analytic or published value and the wall time per
// simulated second, and writes DIR/study.csv, DIR/summary.txt and PNG plots (gnuplot) of error
// against cost.

#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "app/cli/options.hpp"

namespace sph::app {

/// One run of a sweep: a row of study.csv.
struct StudyRow {
    std::string study;       ///< stiffness, dt, spacing, kernel, boundary, surface_step, pressure_solver, surface_tension, viscosity
    std::string scene;       ///< the reference scene (and how it was narrowed)
    std::string parameter;   ///< the knob swept: solver.B, solver.dt, ...
    std::string value;       ///< its value in this run, as text ("1e+05", "muller", ...)
    std::string errorName;   ///< what `error` measures
    double error = 0.0;      ///< percent
    double msPerSimS = 0.0;  ///< wall ms per simulated second (surface: per second of frames at 60 fps)
    /// the same in the process's CPU time (all threads; OpenMP's spin-waits included unless
    /// OMP_WAIT_POLICY=passive): unlike wall time, not raised by another program on the cores
    double cpuMsPerSimS = 0.0;
    long long steps = 0;     ///< solver steps (surface: reconstructions)
    std::size_t particles = 0;
    int threads = 1;
    bool stable = true;      ///< no guard retry, no failure
    unsigned long long retries = 0;
    double maxSpeedMps = std::numeric_limits<double>::quiet_NaN();  ///< fastest particle of the run (tank sweeps)
    std::string method;      ///< the pressure solver of the run (wcsph, dfsph, pbf); the viscosity sweep: explicit, implicit
    double compressionPct = std::numeric_limits<double>::quiet_NaN();  ///< average compression of the run's end, %
    double surgeErrPct = std::numeric_limits<double>::quiet_NaN();     ///< dam-break runs: surge-front error, %
};

/// How much of each sweep to run.
struct StudyPlan {
    double settleS = 0.5;                  ///< hydrostatic runs: simulated seconds
    double averageS = 0.1;                 ///< ... the error is averaged over the last this many
    std::vector<std::string> tankOverrides;  ///< narrows the shipped hydrostatic tank
    double tankDepthM = 0.2;               ///< fluid depth of that tank
    std::vector<double> stiffness;         ///< B, Pa (adaptive dt)
    std::vector<double> dts;               ///< fixed dt, s (at the scene's B)
    std::vector<double> spacings;          ///< dam break, m (h = 1.2 spacings)
    double damBreakTMax = 3.0;             ///< Martin & Moyce's T up to which the front is compared
    std::vector<double> surfaceSteps;      ///< marching-cubes steps as fractions of h
    float ballRadiusM = 0.1f;              ///< the lattice ball the surface sweep reconstructs
    bool kernels = true, boundaries = true;
    /// The pressure-solver sweep: each method's accuracy knob on the tank and on the dam break.
    std::vector<double> wcsphStiffness;     ///< B, Pa
    std::vector<double> dfsphTolerancePct;  ///< dfsph.tolerance_pct
    std::vector<int> pbfIterations;         ///< pbf.iterations
    double solverDamBreakSpacing = 0.014;   ///< m (h = 1.2 spacings)
    /// The effects: a free drop's Rayleigh frequency (R = 0.1 m, sigma = 6 N/m, PBF) against spacing,
    /// and a shear wave's decay with the explicit and the implicit viscosity against mu.
    std::vector<double> rayleighSpacings;   ///< m
    double rayleighS = 2.5;                 ///< simulated seconds of each drop
    std::vector<double> viscosityMus;       ///< Pa s
};

/// The plans: "tiny" (the test's, seconds), "quick" (the docs' figures, < 10 min on 2 cores),
/// "full" (more values, longer settling).
[[nodiscard]] StudyPlan studyPlan(const std::string& size);

/// Runs every sweep of the plan, calling `progress` after each run. `assets` holds scenes/ and
/// reference/. Throws std::runtime_error if a reference file is missing.
[[nodiscard]] std::vector<StudyRow> runAccuracyStudy(const StudyPlan& plan, const std::filesystem::path& assets,
                                                     const std::function<void(const StudyRow&)>& progress = {});

/// A value as study.csv and the summary write it ("%g").
[[nodiscard]] std::string studyNumber(double v);

/// study.csv's text: a header and one line per row.
[[nodiscard]] std::string studyCsv(const std::vector<StudyRow>& rows);
/// Sentences a student can follow ("halving the density error costs x2.1 in time"), one per sweep; for
/// the pressure solvers "at 0.1 % average compression DFSPH costs x12 less time than WCSPH" (measured:
/// interpolated between each method's runs, log-log, at a compression both reached).
[[nodiscard]] std::string studySummary(const std::vector<StudyRow>& rows);
/// A gnuplot script that draws DIR/study_<study>.png for every sweep from DIR/study.csv.
[[nodiscard]] std::string studyGnuplot(const std::vector<StudyRow>& rows);

/// `sphdemo study accuracy [--quick|--full|--tiny] [--out DIR] [--no-plots]`: returns the exit code (0, or
/// 1 when gnuplot is missing, the folder cannot be written or a run failed).
int runStudy(const StudyOptions& o);

}  // namespace sph::app
