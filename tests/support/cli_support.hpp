#pragma once
// What the command-line tests share: running the real binary, a fresh folder per test, a file's bytes.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/command.hpp"

namespace sph::test {

using Result = CommandResult;

/// The sphdemo binary with `args`.
inline Result run(const std::string& args) { return runCommand(std::string(SPHDEMO_BIN) + " " + args); }

/// A fresh folder for a command-line test.
inline std::filesystem::path tempDir(const std::string& name) { return freshTempDir("cli", name); }

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace sph::test
