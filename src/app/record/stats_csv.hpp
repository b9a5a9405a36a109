#pragma once
// DIR/stats.csv of a headless run: one row per frame (docs/command-line.md, "Output"). Its columns
// and their places are a contract: new columns are appended; a stage's `ms_<name>` column exists for
// each stage the scene runs (effects/registry.cpp names them).

#include <cstdio>
#include <string>
#include <vector>

#include "app/runtime/frame_snapshot.hpp"
#include "sim/frame_stats.hpp"
#include "sim/solver.hpp"

namespace sph::app {

class StatsCsv {
public:
    /// Writes the header. `color`: frames are drawn, so each row also names the colour quantity and the
    /// legend's range; `surface`: each row has the surface's triangles and timings.
    StatsCsv(std::FILE* f, const Solver& solver, bool color, bool surface);
    /// The surface's and the colour's cells of the next row (from the drawn frame's snapshot).
    void setSurface(const Snapshot& s);
    void setColor(const Snapshot& s);
    /// One frame's row; false when the write failed (e.g. a full disk). `known`: the frame's
    /// measurements if they were taken already (for the drawn frame).
    bool row(int frame, double time, int steps, const Solver& solver, const FrameStats* known = nullptr);

private:
    std::FILE* f_;
    bool color_, surface_;
    std::string colorCells_, surfaceCells_;
    double lastTime_ = 0.0;
    std::vector<Stage> stages_;
    std::size_t bodies_ = 0;
};

}  // namespace sph::app
