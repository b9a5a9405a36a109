#pragma once
// The window's own record of the frames it shows, under a headless run's stats.csv column names and
// formats: the --stop-at line (one frame's figures) and the browser page's stats.csv download (a row
// per shown frame; docs/web.md).

#include <cstddef>
#include <deque>
#include <filesystem>
#include <string>

#include "app/runtime/frame_snapshot.hpp"

namespace sph::app {

/// "time_s=... steps=... particles=... compression_avg_pct=... compression_max_pct=...
/// kinetic_energy_J=... max_speed_mps=...": stats.csv's names, and its cells' formats.
[[nodiscard]] std::string frameFigures(const Snapshot& s);

class FrameRows {
public:
    /// The columns: those of stats.csv that a shown frame carries, in stats.csv's order.
    static constexpr const char* kHeader =
        "frame,time_s,steps,particles,neighbors_avg,density_err_avg_pct,density_err_max_pct,kinetic_energy_J,max_speed_mps,"
        "mean_height_m,ms_step,compression_avg_pct,compression_max_pct,method,solver_iterations\n";
    /// The newest rows kept: 10 minutes at 60 frames a second (about 4 MB).
    static constexpr std::size_t kMaxRows = 36'000;

    /// One row for a shown frame that ran steps.
    void keep(const Snapshot& s);
    [[nodiscard]] std::size_t size() const { return rows_.size(); }
    /// Writes the header and the rows to `file`, whole or not at all; "" or the reason.
    [[nodiscard]] std::string write(const std::filesystem::path& file) const;

private:
    std::deque<std::string> rows_;
};

}  // namespace sph::app
