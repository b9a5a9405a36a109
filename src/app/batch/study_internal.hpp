#pragma once
// What the studies' files share (study.cpp, study_runs.cpp, study_effects.cpp, validation_report.cpp): the
// stopwatch every run's cost is read from, the output folder's check and the whole-file writer, the sink
// the rows go to, and the effect sweeps.

#include <chrono>
#include <ctime>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "app/batch/study.hpp"

namespace sph::app {

using Clock = std::chrono::steady_clock;

inline double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

/// CPU time of the whole process (all its threads), ms.
inline double processCpuMs() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

/// Wall time and the process's CPU time since it was made: the study reports both; the CPU time
/// does not count what another program on the machine takes of the cores (wall time does).
struct Stopwatch {
    Clock::time_point wall0 = Clock::now();
    double cpu0 = processCpuMs();
    [[nodiscard]] double wallMs() const { return msSince(wall0); }
    [[nodiscard]] double cpuMs() const { return processCpuMs() - cpu0; }
};

/// The output folder, created and proved writable (before the first, minutes-long run); "" or why not.
[[nodiscard]] std::string prepareFolder(const std::filesystem::path& dir);
/// Writes `text` to `file` whole or not at all (writeFileAtomically); "" or why not.
[[nodiscard]] std::string writeText(const std::filesystem::path& file, const std::string& text);

struct RowSink {
    std::vector<StudyRow>& rows;
    const std::function<void(const StudyRow&)>& progress;
    int threads;
    void operator()(StudyRow row) const {
        row.threads = threads;
        rows.push_back(row);
        if (progress) progress(rows.back());
    }
};

/// The effects' sweeps (issue 23): surface tension's Rayleigh frequency against spacing, and the
/// viscosity's two methods on a shear wave against mu.
void effectSweeps(const StudyPlan& plan, const RowSink& add);

}  // namespace sph::app
