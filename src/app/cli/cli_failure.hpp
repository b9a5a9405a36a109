#pragma once
// A refusal is one line, "PROGRAM: what is wrong (PROGRAM --help lists the options)", like every other
// refusal of the program, instead of CLI11's message and a second line.
#include <string>

namespace sph::app {

[[nodiscard]] inline std::string failureLine(const std::string& program, const std::string& what) {
    return program + ": " + what + " (" + program + " --help lists the options)\n";
}

}  // namespace sph::app
