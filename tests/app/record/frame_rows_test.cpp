// The window's own record of its frames (the --stop-at line, the page's stats.csv) against a headless
// run's stats.csv: the same column names, and for the same frame the same cells.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/record/frame_rows.hpp"
#include "app/record/stats_csv.hpp"
#include "app/runtime/frame_snapshot.hpp"
#include "sim/scene/scene.hpp"

using namespace sph;
using namespace sph::app;

namespace {

std::vector<std::string> cells(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
}

std::map<std::string, std::string> byName(const std::string& header, const std::string& row) {
    std::map<std::string, std::string> m;
    const auto h = cells(header), r = cells(row);
    for (std::size_t k = 0; k < h.size() && k < r.size(); ++k) m[h[k]] = r[k];
    return m;
}

}  // namespace

TEST(FrameRows, HoldStatsCsvsColumnsAndCellsForTheSameFrame) {
    const Scene scene = loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/splash.toml");
    Solver solver(scene.setup());
    const int steps = solver.advance(1.0 / 60.0);
    // the headless run's row of this frame
    char* buf = nullptr;
    std::size_t size = 0;
    std::FILE* mem = open_memstream(&buf, &size);
    {
        StatsCsv csv(mem, solver, false, false);
        ASSERT_TRUE(csv.row(1, solver.time(), steps, solver));
    }
    std::fclose(mem);
    std::stringstream headless(std::string(buf, size));
    std::free(buf);
    std::string header, row;
    std::getline(headless, header);
    std::getline(headless, row);
    const auto want = byName(header, row);

    Snapshot s;
    fillSnapshot(solver, ColorQuantity::Speed, 1, steps, 0, s);
    FrameRows rows;
    rows.keep(s);
    const std::filesystem::path file = std::filesystem::temp_directory_path() / "sphdemo_frame_rows_test" / "stats.csv";
    std::filesystem::remove_all(file.parent_path());
    ASSERT_EQ(rows.write(file), "");
    std::ifstream in(file);
    std::string pageHeader, pageRow, extra;
    std::getline(in, pageHeader);
    std::getline(in, pageRow);
    EXPECT_FALSE(std::getline(in, extra)) << "one frame kept, one row";
    EXPECT_EQ(pageHeader + "\n", FrameRows::kHeader);
    const auto got = byName(pageHeader, pageRow);
    for (const std::string& name : cells(pageHeader)) {
        ASSERT_TRUE(want.count(name)) << name << " is not a column of stats.csv";
        // the solve's timing is the frame's own measurement: ms_step differs between two runs
        if (name != "ms_step") {
            EXPECT_EQ(got.at(name), want.at(name)) << name;
        }
    }
    // the --stop-at line names the same figures
    const std::string line = frameFigures(s);
    for (const char* name : {"time_s", "steps", "particles", "compression_avg_pct", "compression_max_pct", "kinetic_energy_J", "max_speed_mps"})
        EXPECT_NE(line.find(std::string(name) + "=" + want.at(name)), std::string::npos) << line << " lacks " << name << "=" << want.at(name);
    std::filesystem::remove_all(file.parent_path());
}

TEST(FrameRows, KeepTheNewestRowsOnly) {
    Snapshot s;
    FrameRows rows;
    for (std::size_t k = 0; k < FrameRows::kMaxRows + 5; ++k) {
        s.frame = static_cast<int>(k);
        rows.keep(s);
    }
    EXPECT_EQ(rows.size(), FrameRows::kMaxRows);
}

TEST(FrameRows, AnUnwritableFolderSaysSoInTheWritersWords) {
    FrameRows rows;
    const std::string err = rows.write("/proc/sphdemo-no-such-folder/stats.csv");
    EXPECT_NE(err.find("cannot write /proc/sphdemo-no-such-folder/stats.csv"), std::string::npos) << err;
}
