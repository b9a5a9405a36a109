// `sphdemo study STUDY`: checks that the output can be written (and that gnuplot is there) before the
// first, minutes-long run, then runs the sweeps and writes the files.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <omp.h>

#include "app/batch/study.hpp"
#include "app/batch/study_internal.hpp"
#include "app/record/frame_recorder.hpp"
#include "app/runtime/assets.hpp"
#include "sim/io/atomic_file.hpp"

namespace fs = std::filesystem;

namespace sph::app {

std::string prepareFolder(const fs::path& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) return "cannot create the output folder " + dir.string() + ": " + (ec ? ec.message() : "not a folder");
    // Fail before an hour of sweeps, not after: the folder must take a file.
    if (std::string err = writeFileAtomically(dir / ".write_test", [](std::FILE*) { return true; }); !err.empty()) return err;
    fs::remove(dir / ".write_test", ec);
    return "";
}

std::string writeText(const fs::path& file, const std::string& text) {
    return writeFileAtomically(file, [&](std::FILE* f) { return std::fwrite(text.data(), 1, text.size(), f) == text.size(); });
}

int runStudy(const StudyOptions& o) {
    if (!o.noPlots && !programOnPath("gnuplot")) {
        std::cerr << "sphdemo study: the plots need gnuplot, which is not installed: `apt-get install gnuplot-nox` (Debian), "
                     "or pass --no-plots for study.csv and summary.txt alone\n";
        return 1;
    }
    const fs::path dir(o.out);
    if (const std::string err = prepareFolder(dir); !err.empty()) {
        std::cerr << "sphdemo study: " << err << "\n";
        return 1;
    }
    const StudyPlan plan = studyPlan(o.size);
    std::cout << "sphdemo study accuracy (" << o.size << ", " << omp_get_max_threads() << " thread(s)) -> " << dir.string() << "\n";
    const auto t0 = Clock::now();
    std::vector<StudyRow> rows;
    try {
        rows = runAccuracyStudy(plan, assetDir(), [](const StudyRow& r) {
            std::printf("  %-12s %-18s %-12s error %9.4g %%  %10.4g ms per simulated s  %8lld steps%s\n", r.study.c_str(), r.parameter.c_str(),
                        r.value.c_str(), r.error, r.msPerSimS, r.steps, r.stable ? "" : "  (unstable)");
            std::fflush(stdout);
        });
    } catch (const std::exception& e) {
        std::cerr << "sphdemo study: " << e.what() << "\n";
        return 1;
    }
    const std::string summary = studySummary(rows);
    std::vector<std::pair<std::string, std::string>> files = {{"study.csv", studyCsv(rows)}, {"summary.txt", summary}};
    if (!o.noPlots) files.emplace_back("study.gp", studyGnuplot(rows));
    for (const auto& [name, text] : files) {
        if (const std::string err = writeText(dir / name, text); !err.empty()) {
            std::cerr << "sphdemo study: " << err << "\n";
            return 1;
        }
    }
    std::cout << "\n" << summary;
    if (!o.noPlots) {
        const std::string cmd = "cd '" + fs::absolute(dir).string() + "' && gnuplot study.gp 2>&1";
        if (std::system(cmd.c_str()) != 0) {
            std::cerr << "sphdemo study: gnuplot failed on " << (dir / "study.gp").string() << " (study.csv and summary.txt are written)\n";
            return 1;
        }
    }
    std::printf("\nsphdemo study: %zu runs in %.0f s -> %s/study.csv, summary.txt%s\n", rows.size(), msSince(t0) / 1000.0, dir.string().c_str(),
                o.noPlots ? "" : ", study.png and study_<sweep>.png");
    return 0;
}

}  // namespace sph::app
