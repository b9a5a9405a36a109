// The browser page's entry point. The page hands its URL's parameters over as a command line
// (web/index.html: ?scene=dam_break&set=method=dfsph -> "dam_break --set method=dfsph"), so the page
// reads them with the desktop's parser and refuses a bad one in the desktop's words; it then shows
// that line and runs the default scene instead of stopping.
#include <iostream>
#include <sstream>
#include <string>

#include "app/cli/command_line.hpp"
#include "app/runtime/assets.hpp"
#include "app/window/window.hpp"
#include "sim/scene/scene.hpp"

namespace {

std::string firstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

int main(int argc, char** argv) {
    using namespace sph;
    using namespace sph::app;
    static Options options;  // the window's frame loop keeps it, and outlives main in the browser
    std::string notice;
    {
        std::ostringstream said;  // the parser's refusal, caught to be shown on the page
        std::streambuf* const terminal = std::cerr.rdbuf(said.rdbuf());
        int exitCode = 0;
        const std::optional<Command> cmd = parseCommandLine(argc, argv, exitCode);
        std::cerr.rdbuf(terminal);
        if (cmd && cmd->kind == Command::Kind::Run) options = cmd->run;
        else if (cmd) notice = "sphdemo: the page runs scenes; compare, study and bench are the desktop program's";
        else notice = firstLine(said.str());
    }
    Scene scene;
    try {
        scene = loadScene(resolveScene(options.scene.empty() ? kDefaultScene : options.scene), options.sets);
    } catch (const SceneError& e) {
        notice = std::string("sphdemo: ") + e.what();
    }
    if (!notice.empty()) {
        std::cout << notice << std::endl;
        options.scene.clear();  // the window's own options (size, stop-at, ...) still hold
        options.sets.clear();
        scene = loadScene(resolveScene(kDefaultScene));
    }
    options.headless = false;
    // the panel's line (its "sphdemo: " is the terminal's)
    const std::string prefix = "sphdemo: ";
    if (notice.starts_with(prefix)) notice.erase(0, prefix.size());
    options.notice = notice.empty() ? "" : notice + " (running " + scene.name + ")";
    return runWindow(options, scene);
}
