#pragma once
// Running the real binary (or any shell command) from a test: exit code and everything it printed.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace sph::test {

struct CommandResult {
    int code = -1;       ///< exit status, -1 if killed by a signal
    std::string output;  ///< stdout and stderr, interleaved
};

/// Runs `command` through /bin/sh with stderr joined to stdout.
inline CommandResult runCommand(const std::string& command) {
    CommandResult r;
    std::FILE* p = popen((command + " 2>&1").c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf{};
    for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) r.output.append(buf.data(), n);
    const int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

/// An empty path under the temp folder, unique to this test process: <tmp>/sphdemo_<group>_<name>_<pid>.
inline std::filesystem::path freshTempDir(const std::string& group, const std::string& name) {
    const auto d = std::filesystem::temp_directory_path() / ("sphdemo_" + group + "_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    return d;
}

}  // namespace sph::test
