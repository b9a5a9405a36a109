// The validation study's checks (validation.hpp): each runs the code its test runs and states the
// claim, the reference and what was measured.
#include "app/batch/validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/frame_stats.hpp"
#include "sim/validation/capillary.hpp"
#include "sim/validation/checks.hpp"
#include "sim/validation/dam_break_reference.hpp"

namespace fs = std::filesystem;

namespace sph::app {

namespace {

std::string fmt(const char* f, double v) {
    char b[256];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

std::string signedPct(double v) { return fmt("%+.1f %%", v); }

struct Checks {
    bool full;
    fs::path assets;
    ValidationResult& out;
    const std::function<void(const ValidationRow&)>& progress;

    void add(ValidationRow r) {
        out.rows.push_back(std::move(r));
        if (progress) progress(out.rows.back());
    }

    [[nodiscard]] Scene shipped(const std::string& name, const std::vector<std::string>& overrides = {}) const {
        return loadScene(assets / "scenes" / (name + ".toml"), overrides);
    }

    // the shipped tank narrowed as its tests run it
    [[nodiscard]] Scene smallTank(const std::vector<std::string>& more = {}) const { return shipped("hydrostatic", validation::narrowTank(more)); }

    /// The layer profile's worst deviation from rho0 g (H - z), % (the top two layers excluded: their
    /// kernels reach past the free surface).
    static double worstLayer(const Scene& scene, const std::vector<double>& z, const std::vector<double>& p, double H) {
        double worst = 0.0;
        for (std::size_t k = 0; k + 2 < z.size(); ++k) {
            const double expected = scene.params.rho0 * 9.81 * (H - z[k]);
            const double e = 100.0 * (p[k] - expected) / expected;
            if (std::abs(e) > std::abs(worst)) worst = e;
        }
        return worst;
    }

    void hydrostatic() {
        const Scene scene = smallTank();
        const validation::SettledTank r = validation::settleTank(scene, 180, 15, 100);
        const double worst = worstLayer(scene, r.layerZ, r.layerP, 0.2);
        add({"hydrostatic", "A tank at rest (WCSPH, the hydrostatic scene) holds the pressure rho0 g (H - z) at every depth",
             "rho0 g (H - z): 1,962 Pa at the floor of 0.2 m of water", "hydrostatics", "worst layer " + signedPct(worst) + " (18 layers below the top two)",
             "5 %", std::abs(worst) <= 5.0 && r.inside, "Hydrostatic.SettledPressureMatchesRhoGDepthAndNothingLeaks"});
    }

    void dfsphAtRest() {
        const Scene scene = smallTank({"method=dfsph"});
        Solver s(scene.setup());
        for (int f = 0; f < 120; ++f) s.advance(1.0 / 60.0);
        const FrameStats st = measure(s);
        const double avg = st.compressionAvgPct.value_or(0.0);
        add({"dfsph_rest", "DFSPH keeps a tank at rest below its density tolerance", "0.1 % average compression (dfsph.tolerance_pct)",
             "the solver's setting", fmt("%.3f %%", avg) + fmt(" (max %.2f %%)", st.compressionMaxPct.value_or(0.0)), "below 0.1 %", avg < 0.1,
             "Hydrostatic.DfsphSettlesBelowItsToleranceAndItsPressureHoldsTheWeight"});
        std::vector<double> z, p;
        validation::tankLayers(s, 100, z, p);
        const double worst = worstLayer(scene, z, p, 0.2);
        add({"dfsph_profile", "DFSPH's tank holds the pressure rho0 g (H - z) at every depth (not claimed: a known error, stated in docs/method.md)",
             "rho0 g (H - z)", "hydrostatics", "worst layer " + signedPct(worst) + ": the layers on the walls carry about double", "5 %",
             std::abs(worst) <= 5.0, "Hydrostatic.DfsphSettlesBelowItsToleranceAndItsPressureHoldsTheWeight (prints it)"});
    }

    void martinMoyce() {
        const std::vector<SurgePoint> measured = readSurgeFront(assets / "reference" / "martin_moyce_1952_surge_front.csv");
        std::vector<std::string> methods = {"dfsph"};
        if (full) methods = {"wcsph", "dfsph", "pbf"};
        ValidationCurve curve{"martin_moyce", "# T Z_measured Z_simulated (" + methods.front() + ")", {}};
        for (const std::string& m : methods) {
            Solver s(shipped("dam_break", {"method=" + m}).setup());
            const SurgeComparison c = compareSurgeFront(s, measured, 0.2, 3.0, 0.175, m == "wcsph" ? 1.0 / 600.0 : 1.0 / 120.0);
            double worst = 0.0;
            for (std::size_t k = 0; k < c.measured.size(); ++k) {
                const double e = 100.0 * (c.simulatedZ[k] - c.measured[k].Z) / c.measured[k].Z;
                if (std::abs(e) > std::abs(worst)) worst = e;
                if (m == methods.front()) curve.rows.push_back({c.measured[k].T, c.measured[k].Z, c.simulatedZ[k]});
            }
            const double tol = m == "pbf" ? 15.0 : 10.0;
            add({"martin_moyce_" + m, "The dam break's surge front follows Martin & Moyce's measurements (" + m + ", the dam_break scene)",
                 "Z(T) at " + std::to_string(c.measured.size()) + " measured times, T <= 3", "Martin & Moyce 1952 (assets/reference/), T shifted by +0.175",
                 "worst point " + signedPct(worst) + fmt(", rms %.1f %%", 100.0 * c.rmsRelError), fmt("%.0f %%", tol),
                 std::abs(worst) <= tol && !s.failed(), m == "wcsph" ? "DamBreak.SurgeFrontFollowsMartinAndMoyce1952WithinTenPercent" : m == "dfsph" ? "DamBreak.DfsphSurgeFrontFollowsMartinAndMoyceWithinTenPercent" : "DamBreak.PbfSurgeFrontFollowsMartinAndMoyceWithinFifteenPercent"});
        }
        out.curves.push_back(std::move(curve));
    }

    void slosh() {
        // the shipped scene's stated frequency against its own tank's first mode
        const Scene sc = shipped("slosh");
        const double L = sc.domain.max.x - sc.domain.min.x, H = sc.blocks.at(0).max.z - sc.blocks.at(0).min.z;
        const double f1Scene = validation::firstSloshModeHz(L, H);
        add({"slosh_scene_mode", "The slosh scene shakes its tank at the tank's first sloshing mode",
             fmt("sqrt(g k tanh(k H)) / 2 pi = %.3f Hz", f1Scene) + fmt(" (L = %.2f m, ", L) + fmt("H = %.2f m)", H), "linear waves (Lamb, Hydrodynamics art. 257)",
             fmt("[motion] frequency = %.3f Hz", sc.motion.frequency_hz), "1 %", std::abs(sc.motion.frequency_hz / f1Scene - 1.0) <= 0.01,
             "(the scene file)"});
        // the response curve of the tests' narrow tank
        const double f1 = validation::firstSloshModeHz(validation::kSloshTankLengthM, validation::kSloshTankDepthM);
        ValidationCurve curve{"slosh", "# f/f1 rise_mm", {}};
        double best = 0.0, bestRatio = 0.0, atHalf = 0.0, atOne = 0.0;
        bool failed = false;
        for (double ratio : {0.5, 0.75, 1.0, 1.25, 1.5}) {
            const validation::Slosh r = validation::sloshRise(ratio * f1, 4.0);
            failed = failed || r.failed;
            curve.rows.push_back({ratio, 1e3 * r.peakRiseM});
            if (r.peakRiseM > best) best = r.peakRiseM, bestRatio = ratio;
            if (ratio == 0.5) atHalf = r.peakRiseM;
            if (ratio == 1.0) atOne = r.peakRiseM;
        }
        add({"slosh_resonance", "A tank shaken at its first mode sloshes highest (0.4 m tank, 0.15 m of water, 4 mm shake, 4 s)",
             fmt("f1 = %.3f Hz", f1), "linear waves (Lamb, Hydrodynamics art. 257)",
             fmt("highest rise at %.2f f1", bestRatio) + fmt(" (%.1f mm)", 1e3 * best), "the sweep's step, 0.25 f1", !failed && std::abs(bestRatio - 1.0) <= 0.25,
             "TankMotion.ShakenAtTheFirstModeSloshesThreeTimesHigherThanAtHalfIt"});
        add({"slosh_half", "... and at half its first mode it stays small", "at least 3 times lower at f1 / 2", "the test's bound",
             fmt("%.1f mm at f1 / 2", 1e3 * atHalf) + fmt(" against %.1f mm at f1", 1e3 * atOne), "3 times", !failed && atOne > 3.0 * atHalf,
             "TankMotion.ShakenAtTheFirstModeSloshesThreeTimesHigherThanAtHalfIt"});
        out.curves.push_back(std::move(curve));
    }

    void ballDrop() {
        // the scene's own claim: its light ball (400 kg/m^3, R = 0.08 m, 3.2 spacings) floats 40 % under
        const Scene sc = shipped("ball_drop");
        const validation::Floating f = validation::floatFirstBody(sc, 4.0, 0.08);
        const double expected = sc.bodies.at(0).density / sc.params.rho0;
        add({"archimedes_ball_drop", "The ball_drop scene's light ball (400 kg/m^3, R = 0.08 m, 2.5 cm spacing, PBF) floats with 40 % of its volume under water",
             fmt("%.2f", expected), "Archimedes", fmt("%.3f", f.fraction), "2 points (0.02)", !f.failed && std::abs(f.fraction - expected) <= 0.02,
             "Bodies.BallDropsLightBallFloatsAsItsNoteSays (the note's 42 %, within a point)"});
    }

    void archimedes() {
        struct Body {
            std::string shape, toml;
            double halfHeight;
        };
        const std::vector<Body> bodies = {
            {"box", "shape = \"box\"\nsize = [0.24, 0.24, 0.12]\ncenter = [0.3, 0.3, 0.38]\n", 0.06},
            {"sphere", "shape = \"sphere\"\nradius = 0.08\ncenter = [0.3, 0.3, 0.42]\n", 0.08},
            // the boat mesh: a flat-bottomed hull, 0.3 x 0.14 m, 0.07 m high (its centroid 3 cm up)
            {"boat", "shape = \"mesh\"\nfile = \"" + (assets / "models" / "boat.obj").generic_string() + "\"\ncenter = [0.3, 0.3, 0.36]\n", 0.0},
        };
        const std::vector<double> densities = full ? std::vector<double>{250.0, 500.0, 750.0} : std::vector<double>{500.0};
        const std::vector<std::string> methods = full ? std::vector<std::string>{"pbf", "dfsph"} : std::vector<std::string>{"pbf"};
        const std::vector<float> spacings = full ? std::vector<float>{0.02f, 0.015f} : std::vector<float>{0.02f};
        for (const Body& b : bodies)
            for (double rho : densities)
                for (const std::string& m : methods)
                    for (float sp : spacings) {
                        const std::string body = "[[body]]\n" + b.toml + fmt("density = %g\n", rho);
                        const Scene sc = parseScene(validation::floatingTank(m, body, sp), "float.toml");
                        const validation::Floating f = validation::floatFirstBody(sc, 4.0, b.halfHeight);
                        const double expected = rho / 1000.0, err = 100.0 * (f.fraction / expected - 1.0);
                        add({"archimedes_" + b.shape, "A " + b.shape + fmt(" of %g kg/m^3 floats with rho_b / rho0 of its volume under water", rho) + " (" + m +
                                 fmt(", %.1f cm spacing)", 100.0 * sp),
                             fmt("%.2f", expected), "Archimedes", fmt("%.3f", f.fraction) + " (" + signedPct(err) + ")", "5 %",
                             !f.failed && std::abs(err) <= 5.0, b.shape == "box" ? "Bodies.LightBoxFloatsWithHalfItsVolumeUnder (within 10 %)" : "(none yet: issue 26)"});
                    }
    }

    void thinWall() {
        const std::vector<std::string> methods = {"pbf", "dfsph", "wcsph"};
        std::size_t through = 0, inside = 0;
        bool failed = false, reached = true;
        for (const std::string& m : methods) {
            const validation::ThinWall r = validation::thinWallAtFiveMetresPerSecond(m);
            through += r.through;
            inside += r.inside;
            failed = failed || r.failed;
            reached = reached && r.contacts > 0;
        }
        add({"thin_wall", "No particle gets through a wall 0.3 spacings thick at 5 m/s (every solver)", "0 particles", "the solids' collision",
             std::to_string(through) + " through, " + std::to_string(inside) + " inside, in 30 frames of each solver", "0",
             through == 0 && inside == 0 && !failed && reached, "Obstacles.NoParticleGetsThroughAThinWallAtFiveMetresPerSecond"});
    }

    void rayleigh() {
        for (float sigma : {2.0f, 6.0f}) {
            RayleighCase c;
            c.sigma = sigma;
            const RayleighRun r = rayleighDrop(c);
            const double err = 100.0 * (r.omega / r.theoryOmega - 1.0);
            add({"rayleigh", fmt("A free drop oscillates at Rayleigh's mode-2 frequency (sigma = %g N/m, R = 0.1 m, 1 cm, PBF)", sigma),
                 fmt("omega = sqrt(8 sigma / (rho R^3)) = %.2f rad/s", r.theoryOmega), "Rayleigh 1879", fmt("%.2f rad/s", r.omega) + " (" + signedPct(err) + ")",
                 "15 %", r.failure.empty() && std::abs(err) <= 15.0, "SurfaceTension.ADropOscillatesAtRayleighsFrequencyAndDampsAtLambsRate"});
        }
    }

    // Young-Laplace: a drop at rest holds an interior pressure 2 sigma / R above the outside's. The
    // pressure is the interior's mechanical one, the virial of its pair forces (validation/capillary.hpp):
    // the solver's p alone also carries the cohesion's own tension, -87 Pa per N/m of sigma, seven times
    // the jump at R = 0.15 m. DFSPH at 0.01 %, mu = 5 Pa s to still the start's wobble (a drop at rest
    // feels none of it), averaged over 2.5-3.5 s, when the drop has settled. Within 15 % at sigma = 5
    // and 10 N/m for a drop 15 spacings in radius; the surface layer is two supports thick, and at 10
    // spacings it is +10 % and +24 % (docs/method.md). The row holds only if the run sampled the settled
    // interior (10 samples or more, over 5,000 particles) and the pressure force's stress is the solver's
    // p within 2 % (its kernel sums' consistency); the suite asserts the row through the page.
    void youngLaplace() {
        for (float sigma : {5.0f, 10.0f}) {
            YoungLaplaceCase c;
            c.sigma = sigma;
            const YoungLaplaceRun r = youngLaplaceDrop(c);
            const double err = 100.0 * (r.jump / r.laplace - 1.0);
            const bool sampled = r.samples >= 10 && r.interior > 5000 && std::abs(r.pressureStress / r.solverPressure - 1.0) <= 0.02;
            add({"young_laplace",
                 fmt("A drop at rest holds 2 sigma / R inside (sigma = %g N/m, R = 0.15 m = 15 spacings, DFSPH; the interior's mechanical pressure, the virial of its pair forces)",
                     sigma),
                 fmt("2 sigma / R = %.1f Pa", r.laplace), "Young-Laplace",
                 fmt("%.1f Pa", r.jump) + " (" + signedPct(err) + fmt(": the pressure force's stress %.0f Pa", r.pressureStress) + fmt(" less the cohesion's tension %.0f Pa)", -r.cohesionStress),
                 "15 %", r.failure.empty() && sampled && std::abs(err) <= 15.0, "Validation.TheCommittedPageMatchesAFreshQuickRun (this row)"});
        }
    }
};

}  // namespace

std::vector<std::string> validationIds() {
    return {"hydrostatic", "dfsph_rest", "martin_moyce", "slosh", "archimedes", "thin_wall", "rayleigh", "young_laplace"};
}

ValidationResult runValidation(bool full, const std::string& only, const fs::path& assets, const std::function<void(const ValidationRow&)>& progress) {
    ValidationResult out;
    Checks c{full, assets, out, progress};
    const auto wanted = [&](const std::string& id) { return only.empty() || id.rfind(only, 0) == 0 || only.rfind(id, 0) == 0; };
    if (wanted("hydrostatic")) c.hydrostatic();
    if (wanted("dfsph_rest")) c.dfsphAtRest();
    if (wanted("martin_moyce")) c.martinMoyce();
    if (wanted("slosh")) c.slosh();
    if (wanted("archimedes")) c.archimedes();
    if (wanted("archimedes_ball_drop")) c.ballDrop();
    if (wanted("thin_wall")) c.thinWall();
    if (wanted("rayleigh")) c.rayleigh();
    if (wanted("young_laplace")) c.youngLaplace();
    return out;
}

}  // namespace sph::app
