#include "app/record/frame_rows.hpp"

#include <cstdio>
#include <optional>
#include <system_error>

#include "sim/io/atomic_file.hpp"

namespace sph::app {

namespace {

/// stats.csv's cell for a figure a scene may not compute: "%.6g", or empty.
std::string cell(const std::optional<double>& v) {
    char b[32] = "";
    if (v) std::snprintf(b, sizeof b, "%.6g", *v);
    return b;
}

}  // namespace

std::string frameFigures(const Snapshot& s) {
    char line[320];
    std::snprintf(line, sizeof line,
                  "time_s=%.6f steps=%d particles=%zu compression_avg_pct=%s compression_max_pct=%s kinetic_energy_J=%.6g "
                  "max_speed_mps=%.6g",
                  s.time_s, s.steps, s.stats.particles, cell(s.stats.compressionAvgPct).c_str(), cell(s.stats.compressionMaxPct).c_str(),
                  s.stats.kineticEnergyJ, s.stats.maxSpeedMps);
    return line;
}

void FrameRows::keep(const Snapshot& s) {
    char row[400];
    std::snprintf(row, sizeof row, "%d,%.6f,%d,%zu,%s,%s,%s,%.6g,%.6g,%.6g,%.4f,%s,%s,%s,%.4g\n", s.frame, s.time_s, s.steps,
                  s.stats.particles, cell(s.stats.neighborsAvg).c_str(), cell(s.stats.densityErrAvgPct).c_str(),
                  cell(s.stats.densityErrMaxPct).c_str(), s.stats.kineticEnergyJ, s.stats.maxSpeedMps, s.stats.meanHeightM, s.msPerStep,
                  cell(s.stats.compressionAvgPct).c_str(), cell(s.stats.compressionMaxPct).c_str(),
                  std::string(methodName(s.params.method)).c_str(), s.steps > 0 ? static_cast<double>(s.solve.iterations) / s.steps : 0.0);
    if (rows_.size() == kMaxRows) rows_.pop_front();
    rows_.emplace_back(row);
}

std::string FrameRows::write(const std::filesystem::path& file) const {
    std::error_code ec;
    if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
    return writeFileAtomically(file, [&](std::FILE* f) {
        if (std::fputs(kHeader, f) < 0) return false;
        for (const std::string& row : rows_)
            if (std::fputs(row.c_str(), f) < 0) return false;
        return true;
    });
}

}  // namespace sph::app
