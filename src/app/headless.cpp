#include "app/headless.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include <unistd.h>

#include "sim/frame_stats.hpp"
#include "sim/particle_ply.hpp"

namespace sph::app {

namespace {

std::string optional(const std::optional<double>& v) {
    if (!v) return "";  // not computed by this scene's stages
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", *v);
    return b;
}

std::string plyName(int frame) {
    char b[32];
    std::snprintf(b, sizeof b, "particles_%05d.ply", frame);
    return b;
}

class StatsCsv {
public:
    StatsCsv(std::FILE* f, const Solver& solver) : f_(f) {
        std::fprintf(f_, "frame,time_s,steps,dt_s,particles,neighbors_avg,density_err_avg_pct,density_err_max_pct,"
                         "kinetic_energy_J,max_speed_mps,mean_height_m,clamps,ms_step");
        for (Stage s : solver.stages()) std::fprintf(f_, ",ms_%s", std::string(stageName(s)).c_str());
        std::fprintf(f_, "\n");
    }
    /// Returns false when the write failed (e.g. a full disk).
    bool row(int frame, double time, int steps, const Solver& solver) {
        const FrameStats st = measure(solver);
        const int n = std::max(1, solver.timedSteps());
        const double dt = steps > 0 ? (time - lastTime_) / steps : 0.0;
        std::fprintf(f_, "%d,%.6f,%d,%.6g,%zu,%s,%s,%s,%.6g,%.6g,%.6g,%llu,%.4f", frame, time, steps, dt, st.particles,
                     optional(st.neighborsAvg).c_str(), optional(st.densityErrAvgPct).c_str(),
                     optional(st.densityErrMaxPct).c_str(), st.kineticEnergyJ, st.maxSpeedMps, st.meanHeightM,
                     static_cast<unsigned long long>(solver.clampCount()), steps > 0 ? solver.stepMs() / n : 0.0);
        for (Stage s : solver.stages()) std::fprintf(f_, ",%.4f", steps > 0 ? solver.stageMs(s) / n : 0.0);
        std::fprintf(f_, "\n");
        lastTime_ = time;
        return std::fflush(f_) == 0 && !std::ferror(f_);
    }

private:
    std::FILE* f_;
    double lastTime_ = 0.0;
};

}  // namespace

int runHeadless(const Options& o, const Scene& scene) {
    namespace fs = std::filesystem;
    const fs::path dir = o.out.empty() ? fs::path("out") / scene.name : fs::path(o.out);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
        std::cerr << "sphdemo: cannot create the output folder " << dir.string() << ": "
                  << (ec ? ec.message() : "a file of that name exists") << "\n";
        return 1;
    }
    const fs::path csvPath = dir / "stats.csv";
    std::FILE* csv = std::fopen(csvPath.c_str(), "w");
    if (!csv) {
        std::cerr << "sphdemo: cannot write " << csvPath.string() << ": " << std::strerror(errno) << "\n";
        return 1;
    }

    Solver solver(scene.setup());
    solver.prime();
    StatsCsv stats(csv, solver);
    const bool tty = isatty(STDOUT_FILENO) != 0;
    int exportCount = 0;
    const auto exportFrame = [&](int frame) {
        if (o.exportEvery <= 0 || frame % o.exportEvery != 0) return true;
        const std::string err = writeParticlesPly(dir / plyName(frame), solver);
        if (!err.empty()) {
            std::cerr << "\nsphdemo: " << err << "\n";
            return false;
        }
        ++exportCount;
        return true;
    };
    const auto fail = [&](const std::string& what) {
        std::fclose(csv);
        if (!what.empty()) std::cerr << "\nsphdemo: " << what << "\n";
        return 1;
    };

    if (!stats.row(0, 0.0, 0, solver)) return fail("cannot write " + csvPath.string() + ": " + std::strerror(errno));
    if (!exportFrame(0)) return fail("");
    const double frameSeconds = 1.0 / o.fps;
    for (int frame = 1; frame <= o.frames; ++frame) {
        solver.resetTimers();
        const int steps = solver.advance(frameSeconds);
        const double t = frame / o.fps;
        if (!stats.row(frame, t, steps, solver)) return fail("cannot write " + csvPath.string() + ": " + std::strerror(errno));
        if (!exportFrame(frame)) return fail("");
        if (tty) {
            std::printf("\rframe %d/%d  t = %.3f s  %d steps/frame  %.2f ms/step   ", frame, o.frames, t, steps,
                        solver.stepMs() / std::max(1, solver.timedSteps()));
            std::fflush(stdout);
        }
    }
    if (std::fclose(csv) != 0) {
        std::cerr << "\nsphdemo: cannot write " << csvPath.string() << ": " << std::strerror(errno) << "\n";
        return 1;
    }
    if (tty) std::printf("\n");
    std::printf("sphdemo: %s: %d frames (%.3f s simulated, %zu particles) -> %s", scene.name.c_str(), o.frames,
                o.frames / o.fps, solver.state().size(), csvPath.string().c_str());
    if (exportCount) std::printf(" and %d PLY file(s)", exportCount);
    std::printf("\n");
    return 0;
}

}  // namespace sph::app
