#pragma once
// A bad command line is refused in one line, "PROGRAM: what is wrong (PROGRAM --help lists the
// options)", like every other refusal, instead of CLI11's message and a second line.
#include <string>

#include <CLI/CLI.hpp>

namespace sph::app {

inline void sayFailuresInOneLine(CLI::App& app, const std::string& program) {
    app.failure_message([program](const CLI::App*, const CLI::Error& e) {
        return program + ": " + e.what() + " (" + program + " --help lists the options)\n";
    });
}

}  // namespace sph::app
