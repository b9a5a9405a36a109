#pragma once
// The command line (the contract in README.md, "Command line").

#include <optional>
#include <string>
#include <vector>

namespace sph::app {

struct Options {
    std::string scene;             ///< name or path; empty = the default scene
    bool headless = false;
    bool check = false;
    std::string render = "none";   ///< headless drawing mode
    int frames = 300;
    double fps = 60.0;
    std::string out;               ///< empty = out/<scene name>
    int exportEvery = 0;           ///< 0 = no particle export
    int threads = 0;               ///< 0 = OpenMP's default (OMP_NUM_THREADS or all cores)
    std::vector<std::string> sets; ///< --set KEY=VALUE, in order
};

/// Parses argv. Returns the options, or the exit code to leave with (0 after --help/--version, 2 for a
/// bad command line, after printing the message).
[[nodiscard]] std::optional<Options> parseCommandLine(int argc, char** argv, int& exitCode);

}  // namespace sph::app
