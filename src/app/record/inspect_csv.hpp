#pragma once
// DIR/inspect.csv of a headless run with --inspect (or a script's inspect events): one row per frame
// with the inspected particle of the frame's last step (docs/teach.md). Its columns and their places are
// a contract: a_<term>_x/y/z for pressure, walls, the force effects the format began with (viscosity,
// gravity, external), sum and solver, then pressure_from_solve; the force effects registered after
// those (effects/registry.cpp) are appended after it, each as a_<name>_x/y/z.

#include <cstdio>

#include "sim/solver.hpp"

namespace sph::app {

void writeInspectHeader(std::FILE* f);
/// One frame's row; an empty row (the frame and its time) when the particle has gone (drained).
/// False when the write failed.
bool writeInspectRow(std::FILE* f, int frame, const Solver& solver);

}  // namespace sph::app
