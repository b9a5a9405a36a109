#pragma once
// The command line: one CLI11 parser for the run (`sphdemo [SCENE] ...`) and its subcommands
// (`sphdemo compare ...`, `sphdemo study ...`, `sphdemo bench ...`); `sphdemo --compare ...` is compare's window form.

#include <optional>

#include "app/cli/options.hpp"

namespace sph::app {

struct Command {
    enum class Kind { Run, Compare, Study, Bench } kind = Kind::Run;
    Options run;
    CompareOptions compare;
    StudyOptions study;
    BenchOptions bench;
};

/// Parses argv. Returns the command, or the exit code to leave with (0 after --help/--version, 2 for a
/// bad command line, after printing the message in one line naming the program).
[[nodiscard]] std::optional<Command> parseCommandLine(int argc, char** argv, int& exitCode);

}  // namespace sph::app
