// The accuracy study's report: study.csv, the summary's sentences and the gnuplot script (study.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "app/batch/study.hpp"

namespace sph::app {

namespace {
std::string num(double v) { return studyNumber(v); }
}  // namespace

std::string studyCsv(const std::vector<StudyRow>& rows) {
    std::ostringstream o;
    o << "study,scene,parameter,value,error_measure,error_pct,wall_ms_per_sim_s,steps,particles,threads,stable,retries,max_speed_mps,"
         "method,compression_avg_pct,surge_err_pct,cpu_ms_per_sim_s\n";
    char b[128], v[32];
    for (const StudyRow& r : rows) {
        std::snprintf(b, sizeof b, "%.6g,%.6g,", r.error, r.msPerSimS);
        v[0] = '\0';  // empty where the sweep does not measure it
        if (std::isfinite(r.maxSpeedMps)) std::snprintf(v, sizeof v, "%.4g", r.maxSpeedMps);
        o << r.study << ",\"" << r.scene << "\"," << r.parameter << "," << r.value << ",\"" << r.errorName << "\"," << b << r.steps << ","
          << r.particles << "," << r.threads << "," << (r.stable ? 1 : 0) << "," << r.retries << "," << v << "," << r.method << ",";
        if (std::isfinite(r.compressionPct)) o << num(r.compressionPct);
        o << ",";
        if (std::isfinite(r.surgeErrPct)) o << num(r.surgeErrPct);
        std::snprintf(b, sizeof b, ",%.6g\n", r.cpuMsPerSimS);
        o << b;
    }
    return o.str();
}

namespace {

/// The rows of one sweep, in plan order.
std::vector<const StudyRow*> sweep(const std::vector<StudyRow>& rows, const std::string& study) {
    std::vector<const StudyRow*> out;
    for (const StudyRow& r : rows)
        if (r.study == study) out.push_back(&r);
    return out;
}

std::string pct(double v) {
    char b[32];
    std::snprintf(b, sizeof b, v >= 10.0 ? "%.0f %%" : (v >= 1.0 ? "%.1f %%" : "%.2g %%"), v);
    return b;
}

std::string times(double v) {
    char b[32];
    std::snprintf(b, sizeof b, v >= 10.0 ? "x%.0f" : "x%.1f", v);
    return b;
}

std::string cost(double msPerSimS) {
    char b[48];
    if (msPerSimS >= 1000.0) std::snprintf(b, sizeof b, "%.3g s", msPerSimS / 1000.0);
    else std::snprintf(b, sizeof b, "%.3g ms", msPerSimS);
    return b;
}

/// "from A to B the error falls E1 -> E2 and the time rises xC: halving the error costs xK in time".
std::string tradeSentence(const StudyRow& a, const StudyRow& b, const std::string& knob) {
    std::ostringstream o;
    const double costRatio = b.msPerSimS / std::max(a.msPerSimS, 1e-9);
    o << knob << " " << a.value << " -> " << b.value << ": " << a.errorName << " " << pct(a.error) << " -> " << pct(b.error)
      << ", time per simulated second " << cost(a.msPerSimS) << " -> " << cost(b.msPerSimS) << " (" << times(costRatio) << ")";
    if (!a.stable && b.stable) {
        o << ": the extra time buys a stable run (" << a.value << " blew up).";
    } else if (b.error < 0.75 * a.error && b.error > 0.0) {
        const double k = std::log(costRatio) / std::log(a.error / b.error);
        o << ": halving the error costs " << times(std::pow(2.0, k)) << " in time.";
    } else {
        o << (b.error < a.error ? ": the extra time buys little accuracy." : ": the extra time buys no accuracy.");
    }
    return o.str();
}

/// A method's wall time per simulated second at average compression c, interpolated log-log between
/// its two runs that bracket c; NaN when c is outside what its runs reached.
double costAtCompression(const std::vector<const StudyRow*>& runs, double c) {
    std::vector<std::pair<double, double>> pts;  // (compression, cost)
    for (const StudyRow* r : runs)
        if (r->stable && r->compressionPct > 0.0 && r->msPerSimS > 0.0) pts.emplace_back(r->compressionPct, r->msPerSimS);
    std::sort(pts.begin(), pts.end());
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
        const auto [c0, t0] = pts[k];
        const auto [c1, t1] = pts[k + 1];
        if (c < c0 || c > c1) continue;
        if (c1 == c0) return std::min(t0, t1);
        const double w = std::log(c / c0) / std::log(c1 / c0);
        return std::exp(std::log(t0) + w * (std::log(t1) - std::log(t0)));
    }
    if (pts.size() == 1 && std::abs(pts[0].first - c) <= 1e-12) return pts[0].second;
    return std::numeric_limits<double>::quiet_NaN();
}

/// "at 0.1 % average compression DFSPH costs x12 less time than WCSPH (...)" for the runs of one scene.
std::string solverComparison(const std::vector<const StudyRow*>& runs, const std::string& method, const std::string& against) {
    std::vector<const StudyRow*> a, b;
    for (const StudyRow* r : runs) {
        if (r->method == method) a.push_back(r);
        if (r->method == against) b.push_back(r);
    }
    const auto range = [](const std::vector<const StudyRow*>& v, double& lo, double& hi) {
        lo = 1e300;
        hi = 0.0;
        for (const StudyRow* r : v)
            if (r->stable && r->compressionPct > 0.0) {
                lo = std::min(lo, r->compressionPct);
                hi = std::max(hi, r->compressionPct);
            }
        return hi > 0.0;
    };
    double alo, ahi, blo, bhi;
    if (!range(a, alo, ahi) || !range(b, blo, bhi)) return "";
    const double lo = std::max(alo, blo), hi = std::min(ahi, bhi);
    if (lo > hi) {
        char t[256];
        std::snprintf(t, sizeof t, "%s and %s reach no common compression (%s: %s .. %s, %s: %s .. %s)", method.c_str(), against.c_str(),
                      method.c_str(), pct(alo).c_str(), pct(ahi).c_str(), against.c_str(), pct(blo).c_str(), pct(bhi).c_str());
        return t;
    }
    // the most accurate level both reach, or 0.1 % when both span it
    const double c = (lo <= 0.1 && 0.1 <= hi) ? 0.1 : lo;
    const double ta = costAtCompression(a, c), tb = costAtCompression(b, c);
    if (!std::isfinite(ta) || !std::isfinite(tb)) return "";
    std::string up = method;
    for (char& ch : up) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    std::string upb = against;
    for (char& ch : upb) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    std::ostringstream o;
    o << "at " << pct(c) << " average compression " << up << " costs " << (ta <= tb ? times(tb / ta) + " less" : times(ta / tb) + " more")
      << " time than " << upb << " (" << cost(ta) << " against " << cost(tb) << " per simulated second, interpolated between runs)";
    return o.str();
}

/// The viscosity sweep: per mu, each method's decay-rate error and cost, and which is cheaper.
void viscosityLines(std::ostream& o, const std::vector<const StudyRow*>& runs) {
    if (runs.empty()) return;
    o << "Viscosity, a shear wave's decay against nu k^2 (" << runs[0]->scene << "), explicit against implicit:\n";
    for (std::size_t k = 0; k < runs.size(); ++k) {
        const StudyRow& a = *runs[k];
        if (a.method != "explicit" || k + 1 >= runs.size() || runs[k + 1]->value != a.value) continue;
        const StudyRow& b = *runs[k + 1];
        o << "  mu = " << a.value << " Pa s: explicit " << pct(a.error) << " at " << cost(a.msPerSimS) << " (" << a.steps << " steps), implicit "
          << pct(b.error) << " at " << cost(b.msPerSimS) << " (" << b.steps << " steps) per simulated second: the implicit solve costs "
          << (b.msPerSimS <= a.msPerSimS ? times(a.msPerSimS / b.msPerSimS) + " less" : times(b.msPerSimS / a.msPerSimS) + " more");
        if (!a.stable || !b.stable) o << " (" << (a.stable ? "implicit" : "explicit") << " not stable)";
        o << ".\n";
    }
}

}  // namespace

std::string studySummary(const std::vector<StudyRow>& rows) {
    std::ostringstream o;
    const auto numeric = [&](const std::string& study, const std::string& title, const std::string& knob) {
        const auto r = sweep(rows, study);
        if (r.size() < 2) return;
        o << title << ":\n";
        for (std::size_t k = 0; k + 1 < r.size(); ++k) o << "  " << tradeSentence(*r[k], *r[k + 1], knob) << "\n";
        for (const StudyRow* x : r)
            if (!x->stable) {
                o << "  " << knob << " = " << x->value << " was not stable: the blow-up guard retried " << x->retries << " step(s)";
                if (std::isfinite(x->maxSpeedMps)) {
                    char b[64];
                    std::snprintf(b, sizeof b, "; the fastest particle reached %.3g m/s", x->maxSpeedMps);
                    o << b;
                }
                o << ".\n";
            }
    };
    const auto pair = [&](const std::string& study, const std::string& title) {
        const auto r = sweep(rows, study);
        if (r.size() < 2) return;
        o << title << ":\n";
        for (const StudyRow* x : r)
            o << "  " << x->value << ": " << x->errorName << " " << pct(x->error) << " at " << cost(x->msPerSimS) << " per simulated second\n";
        const bool cheaperFirst = r[0]->msPerSimS <= r[1]->msPerSimS;
        o << "  " << tradeSentence(cheaperFirst ? *r[0] : *r[1], cheaperFirst ? *r[1] : *r[0], r[0]->parameter) << "\n";
    };
    o << "Errors, in %: bottom density error = mean density of the deepest tenth of the tank's particles above rho0;\n"
         "pressure error = RMS over nine layers of (p - rho0 g (H - z)) / (rho0 g H); surge-front error = RMS of\n"
         "(Z_sim - Z) / Z over Martin & Moyce's points; volume error = |V_mesh / (N s^3) - 1|. Time: wall ms per\n"
         "simulated second (surface: 60 reconstructions).\n\n";
    numeric("stiffness", "Stiffness B, hydrostatic tank, adaptive dt", "B (Pa)");
    numeric("dt", "Fixed time step at B = 1e5 Pa, hydrostatic tank", "dt (s)");
    numeric("spacing", "Particle spacing, dam break against Martin & Moyce (1952)", "spacing (m)");
    pair("kernel", "Kernel at equal h, hydrostatic tank");
    pair("boundary", "Boundary method, hydrostatic tank");
    numeric("surface_step", "Marching-cubes grid step (fractions of h), lattice ball", "step/h");
    numeric("surface_tension", "Surface tension, a free drop's mode-2 frequency against Rayleigh's (R = 0.1 m, sigma = 6 N/m, PBF)",
            "spacing (m)");
    viscosityLines(o, sweep(rows, "viscosity"));
    const auto solvers = sweep(rows, "pressure_solver");
    for (const char* scene : {"hydrostatic (narrowed tank)", "dam_break"}) {
        std::vector<const StudyRow*> runs;
        for (const StudyRow* r : solvers)
            if (r->scene == scene) runs.push_back(r);
        if (runs.empty()) continue;
        o << "Pressure solver, " << scene << " (average compression against time; each method's accuracy knob):\n";
        for (const StudyRow* r : runs) {
            o << "  " << r->method << " " << r->parameter << " = " << r->value << ": compression " << pct(r->compressionPct) << " at "
              << cost(r->msPerSimS) << " per simulated second";
            if (std::isfinite(r->surgeErrPct)) o << ", surge-front error " << pct(r->surgeErrPct);
            if (!r->stable) o << " (not stable: " << r->retries << " retries)";
            o << "\n";
        }
        for (const char* m : {"dfsph", "pbf"}) {
            const std::string line = solverComparison(runs, m, "wcsph");
            if (!line.empty()) o << "  " << line << ".\n";
        }
    }
    return o.str();
}

std::string studyGnuplot(const std::vector<StudyRow>& rows) {
    struct Panel {
        const char* study;
        const char* title;
        bool logError;
    };
    const Panel panels[] = {
        {"stiffness", "Stiffness B (labels: Pa), hydrostatic tank", true},
        {"dt", "Fixed dt at B = 1e5 Pa (labels: s; x = unstable)", true},
        {"spacing", "Spacing on the dam break (labels: m)", false},
        {"kernel", "Kernel at equal h, hydrostatic tank", false},
        {"boundary", "Boundary method, hydrostatic tank", false},
        {"surface_step", "Marching-cubes step (labels: fraction of h)", true},
        {"surface_tension", "Rayleigh frequency of a free drop against spacing (labels: m)", true},
    };
    std::ostringstream o;
    o << "# Drawn by sphdemo study accuracy from study.csv (gnuplot " << "5)\n"
      << "set datafile separator ','\nset grid\nset logscale x\nset key off\nset xlabel 'wall time per simulated second (ms)'\n"
      << "set style line 1 lc rgb '#1f77b4' lw 2 pt 7 ps 1.2\nset style line 2 lc rgb '#d62728' pt 2 ps 2 lw 2\n";
    const auto plot = [&](const Panel& p) {
        const auto r = sweep(rows, p.study);
        if (r.empty()) return;
        o << "set title '" << p.title << "'\nset ylabel '" << r[0]->errorName << " (%)'\n" << (p.logError ? "set logscale y\nset yrange [*:*]\n" : "unset logscale y\nset yrange [0:*]\n");
        const std::string sel = "(strcol(1) eq '" + std::string(p.study) + "' ? $7 : 1/0)";
        o << "plot 'study.csv' every ::1 using " << sel << ":6 with linespoints ls 1, "
          << "'' every ::1 using " << sel << ":6:4 with labels offset char 1,1 font ',9', "
          << "'' every ::1 using (strcol(1) eq '" << p.study << "' && $11 == 0 ? $7 : 1/0):6 with points ls 2\n";
    };
    for (const Panel& p : panels) {
        if (sweep(rows, p.study).empty()) continue;
        o << "set terminal pngcairo noenhanced size 640,420 font 'DejaVu Sans,10'\nset output 'study_" << p.study << ".png'\n";
        plot(p);
        o << "unset output\n";
    }
    // The pressure solvers: one curve per method and scene, compression against time (log-log).
    if (!sweep(rows, "pressure_solver").empty()) {
        o << "set terminal pngcairo noenhanced size 760,480 font 'DejaVu Sans,10'\nset output 'study_pressure_solver.png'\n"
          << "set title 'Pressure solvers: average compression against time (tank: solid, dam break: dashed)'\n"
          << "set logscale xy\nset xlabel 'wall ms per simulated second'\nset ylabel 'average compression (%)'\nset key outside right\n"
          << "plot ";
        const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c"};
        const char* methods[] = {"wcsph", "dfsph", "pbf"};
        bool first = true;
        for (int m = 0; m < 3; ++m) {
            for (const char* scene : {"hydrostatic (narrowed tank)", "dam_break"}) {
                const bool tank = scene[0] == 'h';
                o << (first ? "" : ", ") << "'study.csv' every ::1 using (strcol(1) eq 'pressure_solver' && strcol(14) eq '" << methods[m]
                  << "' && strcol(2) eq '" << scene << "' ? $7 : 1/0):15 with linespoints lw 2 pt 7 dt " << (tank ? 1 : 2)
                  << " lc rgb '" << colours[m] << "' title '" << methods[m] << (tank ? ", tank" : ", dam break") << "'";
                first = false;
            }
        }
        o << "\nunset logscale\nunset key\n";
    }
    // The viscosity: the cost of a simulated second against mu, one curve per method (log-log).
    if (!sweep(rows, "viscosity").empty()) {
        o << "set terminal pngcairo noenhanced size 760,480 font 'DejaVu Sans,10'\nset output 'study_viscosity.png'\n"
          << "set title 'Viscosity on a shear wave: cost against mu (labels: decay-rate error, %)'\n"
          << "set logscale xy\nset xlabel 'mu (Pa s)'\nset ylabel 'wall ms per simulated second'\nset key top left\nplot ";
        const char* colours[] = {"#1f77b4", "#d62728"};
        const char* methods[] = {"explicit", "implicit"};
        for (int m = 0; m < 2; ++m) {
            const std::string sel = "(strcol(1) eq 'viscosity' && strcol(14) eq '" + std::string(methods[m]) + "' ? $4 : 1/0)";
            o << (m ? ", " : "") << "'study.csv' every ::1 using " << sel << ":7 with linespoints lw 2 pt 7 lc rgb '" << colours[m]
              << "' title '" << methods[m] << "', '' every ::1 using " << sel << ":7:(sprintf('%.2g', $6)) with labels offset char 0,1 font ',9' notitle";
        }
        o << "\nunset logscale\nunset key\nset xlabel 'wall time per simulated second (ms)'\n";
    }
    o << "set logscale x\nset terminal pngcairo noenhanced size 1500,1300 font 'DejaVu Sans,10'\nset output 'study.png'\nset multiplot layout 3,3 title 'What accuracy costs in time (sphdemo study accuracy)'\n";
    for (const Panel& p : panels) plot(p);
    o << "unset multiplot\nunset output\n";
    return o.str();
}

}  // namespace sph::app
