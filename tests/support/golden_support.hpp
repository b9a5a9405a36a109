#pragma once
// What the golden and frame tests share: running the binary quietly, the GL skip rule, the golden cases.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/command.hpp"

namespace sph::test {

inline int runQuiet(const std::string& args, std::string* output) {
    const sph::test::CommandResult r = sph::test::runCommand(std::string(SPHDEMO_BIN) + " " + args);
    *output = r.output;
    return r.code;
}

inline std::filesystem::path renderTempDir(const std::string& name) { return freshTempDir("render", name); }

/// GL tests are skipped only where EGL cannot give a context at all, and never when
/// SPHDEMO_REQUIRE_GL=1 (CI on a machine like ours sets it: there a missing context is a failure).
inline bool glMissing(const std::string& output) {
    const bool missing = output.find("cannot render headless") != std::string::npos;
    const char* require = std::getenv("SPHDEMO_REQUIRE_GL");
    return missing && !(require && std::string(require) == "1");
}

struct GoldenCase {
    std::string name, scene, color, render = "points", extra;
    int frames = 0;
};

inline std::vector<GoldenCase> goldenCases() {
    std::vector<GoldenCase> cases;
    std::ifstream in(std::string(SPHDEMO_GOLDEN_DIR) + "/cases.txt");
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream ss(line);
        GoldenCase c;
        if (ss >> c.name >> c.scene >> c.frames >> c.color) {
            ss >> c.render;  // optional
            std::getline(ss, c.extra);  // the options after it, if any
            cases.push_back(c);
        }
    }
    return cases;
}

inline std::string frameFile(int frame) {
    char b[32];
    std::snprintf(b, sizeof b, "frame_%05d.png", frame);
    return b;
}

}  // namespace sph::test
