// Faults a run meets: a full disk, a file-size limit, a killed run, a video past its limit: a message, an
// exit code, and nothing half-written under a final name.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <vector>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/cli_support.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using sph::test::Result;
using sph::test::run;
using sph::test::slurp;
using sph::test::tempDir;

namespace {

/// A PNG that was written whole: the signature at the start, the IEND chunk at the end.
bool completePng(const fs::path& p) {
    const std::string b = slurp(p);
    static const std::string sig("\x89PNG\r\n\x1a\n", 8), iend("\0\0\0\0IEND\xae\x42\x60\x82", 12);
    return b.size() > sig.size() + iend.size() && b.compare(0, sig.size(), sig) == 0 && b.compare(b.size() - iend.size(), iend.size(), iend) == 0;
}

/// A particle PLY whose size is its header's: N vertices of 8 floats.
bool completePly(const fs::path& p) {
    const std::string b = slurp(p);
    const auto end = b.find("end_header\n");
    const auto v = b.find("element vertex ");
    if (end == std::string::npos || v == std::string::npos) return false;
    const std::size_t n = std::stoul(b.substr(v + 15));
    // the row's size from the header (particles: 8 floats; the foam's diffuse particles: 7 floats, a uchar)
    std::size_t row = 0;
    for (std::size_t at = b.find("property "); at != std::string::npos && at < end; at = b.find("property ", at + 1))
        row += b.compare(at, 15, "property float ") == 0 ? 4 : b.compare(at, 15, "property uchar ") == 0 ? 1 : 0;
    return b.size() == end + 11 + n * row;
}

std::vector<fs::path> partFiles(const fs::path& dir) {
    std::vector<fs::path> v;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".part") v.push_back(e.path());
    return v;
}

bool glMissing(const Result& r) { return r.output.find("cannot render headless") != std::string::npos; }

}  // namespace

// A file-size limit (`ulimit -f`, what a full quota looks like): stats.csv grows past it mid-run; the run
// stops with one message, exit 1, and leaves neither a truncated stats.csv nor its part file.
TEST(Faults, AFileSizeLimitMidRunLeavesNoTruncatedCsv) {
    const fs::path out = tempDir("fsize-csv");
    const Result r = sph::test::runCommand("ulimit -f 8; exec " + std::string(SPHDEMO_BIN) + " --headless splash --frames 100 --out " + out.string());
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("cannot write " + (out / "stats.csv").string() + ": File too large"));
    EXPECT_FALSE(fs::exists(out / "stats.csv"));
    EXPECT_TRUE(partFiles(out).empty());
}

// PLY exports and PNG frames past the limit: the run stops at the first file that does not fit, and every
// file left under its own name is whole.
TEST(Faults, AFileSizeLimitLeavesOnlyWholeFramesAndExports) {
    const fs::path out = tempDir("fsize-ply");
    // 4,000 particles x 32 bytes = 128 KB a PLY: past a 64 KiB limit
    Result r = sph::test::runCommand("ulimit -f 64; exec " + std::string(SPHDEMO_BIN) + " --headless free_fall --frames 5 --export-every 1 --out " +
                                     out.string());
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("particles_00000.ply: File too large"));
    EXPECT_FALSE(fs::exists(out / "particles_00000.ply"));
    EXPECT_FALSE(fs::exists(out / "stats.csv"));
    EXPECT_TRUE(partFiles(out).empty());
    const fs::path png = tempDir("fsize-png");
    r = sph::test::runCommand("ulimit -f 16; exec " + std::string(SPHDEMO_BIN) + " --headless splash --render points --size 320x240 --frames 5 --out " +
                              png.string());
    if (glMissing(r)) GTEST_SKIP() << r.output;
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("frame_00000.png: File too large"));
    EXPECT_TRUE(partFiles(png).empty());
    for (const auto& e : fs::directory_iterator(png)) EXPECT_TRUE(completePng(e.path())) << e.path();
}

// A real full disk: a 1 MB tmpfs (needs mount permission: root; skipped otherwise) filled by frames mid-run.
TEST(Faults, AFullDiskKeepsTheWholeFramesAndNothingElse) {
    const fs::path mnt = tempDir("fulldisk");
    fs::create_directories(mnt);
    if (std::system(("mount -t tmpfs -o size=1m tmpfs " + mnt.string() + " 2>/dev/null").c_str()) != 0)
        GTEST_SKIP() << "cannot mount a tmpfs here (not root)";
    const Result r = run("--headless splash --render points --size 320x240 --frames 60 --out " + (mnt / "out").string());
    std::vector<fs::path> frames, others;
    for (const auto& e : fs::directory_iterator(mnt / "out"))
        (e.path().filename().string().rfind("frame_", 0) == 0 && e.path().extension() == ".png" ? frames : others).push_back(e.path());
    int whole = 0;
    for (const fs::path& f : frames) whole += completePng(f) ? 1 : 0;
    std::system(("umount " + mnt.string()).c_str());
    if (glMissing(r)) GTEST_SKIP() << r.output;
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("No space left on device"));
    EXPECT_GT(frames.size(), 3u) << "the disk filled up before the first frames";
    EXPECT_LT(frames.size(), 61u);
    EXPECT_EQ(whole, static_cast<int>(frames.size())) << "a truncated frame kept its name";
    EXPECT_TRUE(others.empty()) << others.front();  // no stats.csv, no part file
}

// A video past the limit: ffmpeg fails, the run says so (with ffmpeg's own words above), exit 1, and
// neither the MP4 nor its part file is left.
TEST(Faults, AVideoPastTheLimitLeavesNoMp4) {
    if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) GTEST_SKIP() << "no ffmpeg";
    const fs::path out = tempDir("fsize-mp4");
    fs::create_directories(out);
    const Result r = sph::test::runCommand("ulimit -f 100; exec " + std::string(SPHDEMO_BIN) + " --headless splash --size 640x360 --frames 300 --video " +
                                           (out / "v.mp4").string() + " --out " + (out / "o").string());
    if (glMissing(r)) GTEST_SKIP() << r.output;
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("no video was kept"));
    EXPECT_FALSE(fs::exists(out / "v.mp4"));
    EXPECT_FALSE(fs::exists(out / "v.mp4.part"));
    EXPECT_FALSE(fs::exists(out / "o" / "stats.csv"));
}

// kill -9 in the middle of a recording: every frame and export under its own name is whole; stats.csv
// is only its part file (the run never finished).
TEST(Faults, KillNineMidRecordingLeavesOnlyWholeFiles) {
    const fs::path out = tempDir("kill9");
    fs::create_directories(out);
    // sphdemo's own words go to a log beside the folder: if it stopped before the kill, they say why
    const fs::path log = out.string() + ".log";
    const std::string cmd = std::string(SPHDEMO_BIN) + " --headless splash --render points --size 320x240 --frames 2000 --export-every 1 --out " +
                            out.string() + " > " + log.string() + " 2>&1 & pid=$!; n=0; while [ $n -lt 8 ]; do sleep 0.05; n=$(ls " + out.string() +
                            " | grep -c '^frame_.*png$'); kill -0 $pid 2>/dev/null || break; done; kill -9 $pid; wait $pid; echo killed $?";
    const Result r = sph::test::runCommand(cmd);
    if (!fs::exists(out / "frame_00000.png") && !fs::exists(out / "stats.csv.part")) GTEST_SKIP() << "no EGL here: " << r.output;
    EXPECT_THAT(r.output, HasSubstr("killed 137")) << "sphdemo stopped before the kill, saying: " << slurp(log);  // 128 + SIGKILL: it was still running
    int frames = 0, plys = 0;
    for (const auto& e : fs::directory_iterator(out)) {
        const std::string name = e.path().filename().string();
        if (e.path().extension() == ".png") {
            ++frames;
            EXPECT_TRUE(completePng(e.path())) << name;
        } else if (e.path().extension() == ".ply") {
            ++plys;
            EXPECT_TRUE(completePly(e.path())) << name;
        } else {
            EXPECT_TRUE(e.path().extension() == ".part") << name << ": only part files may be unfinished";
        }
    }
    EXPECT_GE(frames, 8);
    EXPECT_GE(plys, 1);
    EXPECT_FALSE(fs::exists(out / "stats.csv"));
    EXPECT_TRUE(fs::exists(out / "stats.csv.part"));
}

