// The command line as users and scripts see it: exit codes, messages, output files, determinism.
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

TEST(Cli, HelpAndVersionExitZero) {
    const Result h = run("--help");
    EXPECT_EQ(h.code, 0);
    EXPECT_THAT(h.output, HasSubstr("--headless"));
    EXPECT_THAT(h.output, HasSubstr("--export-every"));
    const Result v = run("--version");
    EXPECT_EQ(v.code, 0);
    EXPECT_THAT(v.output, HasSubstr("sphdemo 0."));
}

TEST(Cli, CheckPrintsResolvedParametersAndStages) {
    const Result r = run("--check lecture --set B=1000");
    EXPECT_EQ(r.code, 0);
    EXPECT_THAT(r.output, HasSubstr("64000 fluid"));
    EXPECT_THAT(r.output, HasSubstr("B = 1000 Pa"));
    EXPECT_THAT(r.output, HasSubstr("neighbors -> density -> pressure -> viscosity -> gravity -> integrate -> boundary"));
    const Result f = run("--check free_fall");
    EXPECT_THAT(f.output, HasSubstr("stages      gravity -> integrate -> boundary"));
}

TEST(Cli, HeadlessWritesOneStatsRowPerFrameWithOnlyTheStagesThatRan) {
    const fs::path out = tempDir("stats");
    const Result r = run("--headless free_fall --frames 12 --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    std::istringstream csv(slurp(out / "stats.csv"));
    std::string header, line;
    std::getline(csv, header);
    for (const char* col : {"frame", "time_s", "steps", "dt_s", "particles", "neighbors_avg", "density_err_avg_pct",
                            "density_err_max_pct", "kinetic_energy_J", "max_speed_mps", "ms_step", "ms_gravity",
                            "ms_integrate", "ms_boundary"})
        EXPECT_THAT(header, HasSubstr(col));
    EXPECT_THAT(header, Not(HasSubstr("ms_neighbors")));
    EXPECT_THAT(header, Not(HasSubstr("ms_density")));
    EXPECT_THAT(header, Not(HasSubstr("ms_pressure")));
    int rows = 0;
    std::string last;
    while (std::getline(csv, line)) {
        ++rows;
        last = line;
    }
    EXPECT_EQ(rows, 13);  // frame 0 (the initial state) to frame 12
    // Each frame is exactly 1/60 s in ceil((1/60) / 0.0005) = 34 equal steps.
    EXPECT_THAT(last, ::testing::StartsWith("12,0.200000,34,"));
    fs::remove_all(out);
}

// A scene named "../../escape" writes into out/escape below the working folder, nowhere else.
TEST(Cli, ASceneNameCannotWriteOutsideOut) {
    const fs::path dir = tempDir("contained");
    fs::create_directories(dir / "work" / "deeper");
    {
        std::ofstream f(dir / "work" / "deeper" / "evil.toml");
        f << "name = \"../../escape\"\neffects = [\"gravity\"]\n[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n"
             "[[fluid]]\nmin = [0, 0, 0]\nmax = [0.2, 0.2, 0.2]\n[particles]\nspacing = 0.05\n";
    }
    const fs::path work = dir / "work" / "deeper";
    const Result r = sph::test::runCommand("cd '" + work.string() + "' && " + std::string(SPHDEMO_BIN) + " --headless evil.toml --frames 2");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::exists(work / "out" / "escape" / "stats.csv"));
    EXPECT_FALSE(fs::exists(dir / "escape"));
    EXPECT_FALSE(fs::exists(dir / "work" / "escape"));
    fs::remove_all(dir);
}

// A headless run ends with its real-time factor: simulated seconds per wall second, start-up excluded.
TEST(Cli, HeadlessEndsWithTheRealTimeFactor) {
    const fs::path out = tempDir("realtime");
    const Result r = run("--headless free_fall --frames 30 --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_THAT(r.output, ::testing::ContainsRegex("; 0\\.50 s simulated in [0-9.]+ s: [0-9.e+-]+x real time\n$"));
    fs::remove_all(out);
}

// --out naming an existing file is bad input: exit 2, one line, nothing written.
TEST(Cli, OutIsAnExistingFileIsBadInput) {
    const fs::path dir = tempDir("outfile");
    fs::create_directories(dir);
    { std::ofstream(dir / "taken") << "x"; }
    const Result r = run("--headless free_fall --frames 2 --out " + (dir / "taken").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_THAT(r.output, HasSubstr("--out: '" + (dir / "taken").string() + "' exists and is not a folder"));
    EXPECT_EQ(slurp(dir / "taken"), "x");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
    fs::remove_all(dir);
}

// The pressure solvers' columns come after all the older ones (scripts index those by position).
TEST(Cli, StatsCsvAppendsCompressionAndTheSolversIterations) {
    const fs::path out = tempDir("dfsph");
    const Result r = run("--headless dam_break --frames 3 --set method=dfsph --set particles.spacing=0.02 --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    std::istringstream csv(slurp(out / "stats.csv"));
    std::string header, line, last;
    std::getline(csv, header);
    EXPECT_THAT(header, HasSubstr(",retries,compression_avg_pct,compression_max_pct,method,solver_iterations,"
                                  "divergence_iterations,divergence_err_pct,solver_capped_steps,"));
    // (play's columns follow: emitted, drained, solid_contacts, pointer; no bodies in this scene; then
    // the foam's spray, foam, bubbles, then the implicit viscosity's iterations and residual)
    EXPECT_THAT(header, ::testing::EndsWith(",solver_capped_steps,emitted,drained,solid_contacts,pointer,spray,foam,bubbles,visc_iterations,visc_residual"));
    while (std::getline(csv, line)) last = line;
    // the last row: the method, at least the two density iterations DFSPH always takes, no cap hit
    std::vector<std::string> cells;
    for (std::size_t b = 0;;) {
        const auto e = last.find(',', b);
        cells.push_back(last.substr(b, e == std::string::npos ? std::string::npos : e - b));
        if (e == std::string::npos) break;
        b = e + 1;
    }
    ASSERT_GE(cells.size(), 11u);
    const std::size_t n = cells.size() - 9;  // before play's four, the foam's three and the viscosity's two
    EXPECT_EQ(cells[n - 5], "dfsph");
    EXPECT_GE(std::stod(cells[n - 4]), 2.0);
    EXPECT_GE(std::stod(cells[n - 3]), 1.0);
    EXPECT_LT(std::stod(cells[n - 7]), 0.2) << "average compression, % (tolerance 0.1 %)";
    EXPECT_EQ(cells[n - 1], "0");
    fs::remove_all(out);
}

TEST(Cli, PlyExportIsBinaryLittleEndianWithTheAgreedProperties) {
    const fs::path out = tempDir("ply");
    const Result r = run("--headless droplet --frames 4 --export-every 2 --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* f : {"particles_00000.ply", "particles_00002.ply", "particles_00004.ply"}) EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_FALSE(fs::exists(out / "particles_00001.ply"));
    const std::string ply = slurp(out / "particles_00004.ply");
    const std::string head = ply.substr(0, ply.find("end_header\n") + 11);
    EXPECT_THAT(head, ::testing::StartsWith("ply\nformat binary_little_endian 1.0\n"));
    EXPECT_THAT(head, HasSubstr("comment time_s 0.0666666"));
    EXPECT_THAT(head, HasSubstr("element vertex 2000\n"));
    EXPECT_THAT(head, HasSubstr("property float x\nproperty float y\nproperty float z\nproperty float vx\nproperty float vy\n"
                                "property float vz\nproperty float density\nproperty float pressure\nend_header\n"));
    EXPECT_EQ(ply.size(), head.size() + 2000u * 8u * 4u);
    fs::remove_all(out);
}

TEST(Cli, OneAndTwoThreadsGiveIdenticalPlyBytes) {
    // Walls, pressure, viscosity and gravity all run in the hydrostatic scene.
    const fs::path a = tempDir("det1"), b = tempDir("det2");
    ASSERT_EQ(run("--headless hydrostatic --frames 6 --export-every 6 --threads 1 --out " + a.string()).code, 0);
    ASSERT_EQ(run("--headless hydrostatic --frames 6 --export-every 6 --threads 2 --out " + b.string()).code, 0);
    const std::string pa = slurp(a / "particles_00006.ply"), pb = slurp(b / "particles_00006.ply");
    EXPECT_GT(pa.size(), 1000u);
    EXPECT_TRUE(pa == pb) << "PLY bytes differ between 1 and 2 threads";
    fs::remove_all(a);
    fs::remove_all(b);
}

TEST(Cli, BadSceneExitsTwoWithTheMessageAndWritesNothing) {
    const fs::path dir = tempDir("bad");
    fs::create_directories(dir);
    const fs::path bad = dir / "broken.toml";
    std::ofstream(bad) << "effects = [\"gravity\"]\n[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n[solver]\nh = \"big\"\n";
    const fs::path out = dir / "out";
    const Result r = run("--headless " + bad.string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr(bad.string() + ":6: solver.h: must be a number (got string)"));
    EXPECT_FALSE(fs::exists(out)) << "nothing may be written for bad input";

    std::ofstream(bad) << "effects = [\"gravity\"\n";
    EXPECT_EQ(run("--headless " + bad.string() + " --out " + out.string()).code, 2);
    EXPECT_FALSE(fs::exists(out));
    fs::remove_all(dir);
}

TEST(Cli, EachKindOfBadInputExitsTwo) {
    const struct {
        const char* args;
        const char* message;
    } cases[] = {
        {"--headless no_such_scene", "scene file not found"},
        {"--headless no_such_scene", "shipped scenes: "},
        {"--headless lecture --set dt=5", "--set dt=5: solver.dt: 5 is out of range; allowed: 1e-07 .. 0.05 s"},
        {"--headless lecture --set solver.visc=1", "unknown key"},
        {"--check lecture --set fluid.0.max=[0.6,0.2,0.7]", "lies outside the domain"},
        {"--check lecture --set particles.max_count=1000", "more than the limit of 1000"},
        {"--headless lecture --frames -3", "--frames"},
        {"--headless lecture --render fancy", "--render"},
        {"--headless lecture --size 320", "is not WxH with 16 <= W, H <= 8192"},
        {"--headless lecture --size 10x10", "is not WxH"},
        {"--headless lecture --size 640x480x3", "is not WxH"},
        {"--headless lecture --render none --ui", "--ui: needs --render points"},
        {"--headless lecture --render none --video a.mp4", "--video: needs --render points"},
        {"--headless lecture --color rainbow", "--color"},
        {"lecture --press Q@3", "is not KEY@FRAME with KEY one of P, S, R, V, space, Tab, Esc, Left, Right, Up, Down, G, X"},
        {"lecture --press P@-1", "is not KEY@FRAME"},
        {"--headless splash --threads 0", "--threads: Value 0 not in range 1 to 256"},
        {"--headless splash --bogus", "The following argument was not expected: --bogus"},
        {"--headless splash --inspect 99999", "allowed: an id from 0 to 5759"},
        {"--headless splash --script /nonexistent.toml", "/nonexistent.toml: script file not found"},
        {"compare splash --left kernel=foo --right kernel=muller", "--left: --set kernel=foo: solver.kernel: 'foo' is not known"},
        {"compare splash --left kernel=muller", "--left: "},
        {"compare splash --right kernel=muller", "is 1 particle spacings; allowed: 1.2 .. 12 spacings"},
        {"study accuracy --bogus", "The following argument was not expected: --bogus"},
        {"bench no_such_scene", "sphdemo bench: "},
        {"bench splash --seconds 0", "--seconds"},
        {"bench splash --set spacing=-1", "particles.spacing"},
    };
    // in an empty working folder: a refusal writes nothing, not even the default out/
    const fs::path cwd = tempDir("badinput");
    fs::create_directories(cwd);
    for (const auto& c : cases) {
        const Result r = sph::test::runCommand("cd " + cwd.string() + " && " + SPHDEMO_BIN + " " + c.args);
        EXPECT_EQ(r.code, 2) << c.args;
        EXPECT_THAT(r.output, HasSubstr(c.message)) << c.args;
        // one line: the message, naming the program (CLI11's own errors gave a second, "Run with --help")
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.args << ": " << r.output;
        EXPECT_THAT(r.output, ::testing::StartsWith("sphdemo")) << c.args;
        EXPECT_TRUE(fs::is_empty(cwd)) << c.args << " wrote into its working folder";
    }
    fs::remove_all(cwd);
}

TEST(Cli, UnwritableOutputFolderExitsOneWithAMessage) {
    // A folder below a regular file cannot be created, even by root.
    const fs::path dir = tempDir("unwritable");
    fs::create_directories(dir);
    const fs::path file = dir / "a_file";
    std::ofstream(file) << "x";
    const Result r = run("--headless free_fall --frames 2 --out " + (file / "sub").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_THAT(r.output, HasSubstr("cannot create the output folder"));
    fs::remove_all(dir);
}

TEST(Cli, PipedRunsStayQuietButForTheSummary) {
    const fs::path out = tempDir("quiet");
    const Result r = run("--headless free_fall --frames 30 --out " + out.string());
    EXPECT_EQ(r.code, 0);
    EXPECT_THAT(r.output, Not(HasSubstr("\r")));
    EXPECT_THAT(r.output, HasSubstr("stats.csv"));
    fs::remove_all(out);
}

TEST(Cli, TerminalRunsShowProgress) {
    // util-linux `script` gives the program a pseudo-terminal as stdout.
    if (std::system("command -v script > /dev/null 2>&1") != 0) GTEST_SKIP() << "util-linux script is not installed";
    const fs::path out = tempDir("tty");
    const Result r = sph::test::runCommand("script -qec \"" + std::string(SPHDEMO_BIN) +
                                           " --headless free_fall --frames 5 --out " + out.string() + "\" /dev/null");
    EXPECT_EQ(r.code, 0);
    EXPECT_THAT(r.output, HasSubstr("\rframe 5/5  t = 0.083 s  34 steps/frame"));
    fs::remove_all(out);
}

// --render points writes one upright PNG per frame (frame 0 = the initial state) at --size, besides the
// stats, and names the colour quantity and its range in stats.csv.
TEST(Cli, RenderPointsWritesOnePngPerFrameAtTheRequestedSize) {
    const fs::path dir = tempDir("pngs");
    const Result r = run("--headless free_fall --render points --frames 3 --size 96x64 --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("4 PNG frame(s) 96x64"));
    for (int k = 0; k <= 3; ++k) {
        const std::string png = slurp(dir / ("frame_0000" + std::to_string(k) + ".png"));
        ASSERT_GE(png.size(), 24u) << k;
        EXPECT_EQ(png.substr(1, 3), "PNG");
        // IHDR: width and height, big-endian, at bytes 16..23.
        const auto be32 = [&](std::size_t o) {
            return (unsigned(std::uint8_t(png[o])) << 24) | (unsigned(std::uint8_t(png[o + 1])) << 16) |
                   (unsigned(std::uint8_t(png[o + 2])) << 8) | unsigned(std::uint8_t(png[o + 3]));
        };
        EXPECT_EQ(be32(16), 96u);
        EXPECT_EQ(be32(20), 64u);
    }
    EXPECT_FALSE(fs::exists(dir / "frame_00004.png"));
    // the colour columns follow the older ones; the pressure solvers' come last
    EXPECT_THAT(slurp(dir / "stats.csv"), HasSubstr(",retries,color,color_min,color_max,compression_avg_pct,"));
    // No temporary files are left behind.
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().extension() != ".part", true) << e.path();
    fs::remove_all(dir);
}

TEST(Cli, RenderNoneStaysSimulationOnly) {
    const fs::path dir = tempDir("none");
    const Result r = run("--headless free_fall --frames 2 --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_FALSE(fs::exists(dir / "frame_00000.png"));
    EXPECT_THAT(slurp(dir / "stats.csv"), Not(HasSubstr("color")));
    fs::remove_all(dir);
}

// --video pipes the frames to ffmpeg: an H.264 yuv420p MP4 with one video frame per simulated frame.
TEST(Cli, VideoWritesAnH264Mp4WithEveryFrame) {
    if (std::system("command -v ffmpeg > /dev/null 2>&1 && command -v ffprobe > /dev/null 2>&1") != 0) {
        GTEST_SKIP() << "ffmpeg is not installed (scripts/setup installs it)";
    }
    const fs::path dir = tempDir("video");
    const fs::path mp4 = dir / "clip.mp4";
    const Result r = run("--headless free_fall --frames 11 --size 160x120 --video " + mp4.string() + " --out " +
                         (dir / "run").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::exists(mp4));
    EXPECT_FALSE(fs::exists(fs::path(mp4).concat(".part")));
    EXPECT_FALSE(fs::exists(dir / "run" / "frame_00000.png")) << "--video alone writes no PNG sequence";
    const Result probe = sph::test::runCommand("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                                               "stream=codec_name,pix_fmt,width,height,nb_read_frames -of csv=p=0 " +
                                               mp4.string());
    EXPECT_EQ(probe.output, "h264,160,120,yuv420p,12\n");
    fs::remove_all(dir);
}

TEST(Cli, VideoWithoutFfmpegSaysHowToGetItAndWritesNothing) {
    const fs::path dir = tempDir("noffmpeg");
    // Run with a PATH that has no ffmpeg (the binary is called by its full path).
    const Result r = sph::test::runCommand("env PATH=/nonexistent " + std::string(SPHDEMO_BIN) +
                                           " --headless free_fall --frames 2 --video " + (dir / "a.mp4").string() +
                                           " --out " + (dir / "run").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_THAT(r.output, HasSubstr("apt-get install ffmpeg"));
    EXPECT_FALSE(fs::exists(dir)) << "nothing may be written";
    fs::remove_all(dir);
}

// A write that fails part-way (here a file-size limit, as a full disk would) stops the run with a
// message and exit 1, and leaves no half-written image.
TEST(Cli, AFailedFrameWriteStopsWithAMessageAndLeavesNoHalfImage) {
    const fs::path dir = tempDir("full");
    const Result r = sph::test::runCommand("bash -c 'ulimit -f 200; " + std::string(SPHDEMO_BIN) +
                                           " --headless splash --render points --frames 20 --size 1280x720 --out " +
                                           dir.string() + "'");
    EXPECT_EQ(r.code, 1) << "(-1: killed instead of stopping) " << r.output;
    EXPECT_THAT(r.output, HasSubstr("cannot write"));
    EXPECT_THAT(r.output, HasSubstr("frame_"));
    // The limit is per file and a 1280x720 frame is larger, so the very first frame fails: no frame_00000.png,
    // no .part left over.
    EXPECT_FALSE(fs::exists(dir / "frame_00000.png"));
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".part") << e.path();
    fs::remove_all(dir);
}

// scripts/run passes its defaults first (--render points --frames 300); the user's own value, given
// later, wins. --set and --press keep every occurrence.
TEST(Cli, ALaterOptionOverridesAnEarlierOne) {
    const fs::path dir = tempDir("later");
    const Result r = run("--headless free_fall --frames 300 --frames 2 --set dt=0.001 --set mu=1 --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("free_fall: 2 frames"));
    const std::string csv = slurp(dir / "stats.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << "header + frames 0..2";
    EXPECT_THAT(csv, HasSubstr(",17,0.00098"));  // dt = 0.001: 17 steps of 0.98 ms per frame
    fs::remove_all(dir);
}

// --export-mesh-every K writes the marching-cubes surface as binary little-endian PLY (vertices with
// normals, faces as index lists), with the triangle count stats.csv reports for that frame.
TEST(Cli, MeshExportIsBinaryPlyWithNormalsAndTheReportedTriangles) {
    const fs::path dir = tempDir("mesh");
    const Result r = run("--headless dam_break --frames 2 --export-mesh-every 2 --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("2 surface mesh(es)"));
    EXPECT_FALSE(fs::exists(dir / "frame_00000.png")) << "exporting meshes draws nothing";
    const std::string ply = slurp(dir / "surface_00002.ply");
    const auto end = ply.find("end_header\n");
    ASSERT_NE(end, std::string::npos);
    const std::string header = ply.substr(0, end);
    EXPECT_THAT(header, HasSubstr("format binary_little_endian 1.0"));
    EXPECT_THAT(header, HasSubstr("property float nx"));
    EXPECT_THAT(header, HasSubstr("property list uchar uint vertex_indices"));
    std::size_t vertices = 0, faces = 0;
    std::sscanf(header.substr(header.find("element vertex")).c_str(), "element vertex %zu", &vertices);
    std::sscanf(header.substr(header.find("element face")).c_str(), "element face %zu", &faces);
    ASSERT_GT(faces, 1000u);
    EXPECT_EQ(ply.size() - end - 11, vertices * 24 + faces * 13) << "body size";
    // The same triangle count in stats.csv (last column group: triangles, ms_surface_field, ms_surface_mesh).
    const std::string csv = slurp(dir / "stats.csv");
    EXPECT_THAT(csv.substr(0, csv.find('\n')), HasSubstr(",triangles,ms_surface_field,ms_surface_mesh"));
    EXPECT_THAT(csv, HasSubstr("," + std::to_string(faces) + ","));
    fs::remove_all(dir);
}

// The surface costs nothing unless it is drawn or exported: no columns, no mesh.
TEST(Cli, PointsRenderingNeverComputesTheSurface) {
    const fs::path dir = tempDir("nosurface");
    const Result r = run("--headless free_fall --render points --frames 1 --size 64x48 --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_THAT(slurp(dir / "stats.csv"), Not(HasSubstr("triangles")));
    fs::remove_all(dir);
}

// When the blow-up guard gives up, a headless run stops with exit code 3 and says why; the frames
// before stay in stats.csv.
TEST(Cli, ABlowUpTheGuardCannotStopExitsThreeWithTheReason) {
    const fs::path dir = tempDir("blowup");
    // mu = 1e4 Pa s with a fixed 16.7 ms step (2,000 times the viscous limit) and no retries allowed:
    // in frame 2 a step squeezes the block against the walls to 5 rho0 at once (the density criterion)
    // and the guard has to give up there.
    const Result r = run("--headless " + std::string(SPHDEMO_ASSET_DIR) +
                         "/scenes/hard/corner_crash.toml --frames 5 --set mu=10000 --set solver.adaptive_dt=false --set dt=0.05"
                         " --set solver.max_retries=0 --out " + dir.string());
    EXPECT_EQ(r.code, 3) << r.output;
    EXPECT_THAT(r.output, HasSubstr("the simulation blew up in frame 2"));
    EXPECT_THAT(r.output, HasSubstr("a density reached"));
    EXPECT_THAT(r.output, HasSubstr("above the bound of 1875 kg/m^3"));
    EXPECT_THAT(r.output, HasSubstr("solver.max_retries = 0: no retry"));
    EXPECT_THAT(r.output, HasSubstr("adaptive_dt"));
    const std::string csv = slurp(dir / "stats.csv");
    EXPECT_GE(std::count(csv.begin(), csv.end(), '\n'), 3) << "the header, frame 0 and the frames before the stop";
    EXPECT_THAT(csv.substr(0, csv.find('\n')), HasSubstr(",dt_limit,dt_min_s,sound_speed_mps,cfl_number,retries"));
    fs::remove_all(dir);
}

// `sphdemo study accuracy`: what is wrong is said before the first (minutes-long) run.
TEST(Cli, StudyWithoutGnuplotSaysHowToGetItAndWritesNothing) {
    const fs::path dir = tempDir("study_nognuplot");
    const Result r = sph::test::runCommand("env PATH=/nonexistent " + std::string(SPHDEMO_BIN) + " study accuracy --tiny --out " + dir.string());
    EXPECT_EQ(r.code, 1);
    EXPECT_THAT(r.output, HasSubstr("apt-get install gnuplot-nox"));
    EXPECT_THAT(r.output, HasSubstr("--no-plots"));
    EXPECT_FALSE(fs::exists(dir)) << "nothing may be written";
}

TEST(Cli, StudyIntoAnUnwritableFolderExitsOneAtOnce) {
    const fs::path dir = tempDir("study_unwritable");
    fs::create_directories(dir);
    std::ofstream(dir / "a_file") << "x";
    const Result r = run("study accuracy --tiny --no-plots --out " + (dir / "a_file" / "sub").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_THAT(r.output, HasSubstr("cannot create the output folder"));
    EXPECT_THAT(r.output, Not(HasSubstr("stiffness"))) << "no sweep ran";
    fs::remove_all(dir);
}

TEST(Cli, StudyNamesTheStudiesItKnows) {
    const Result r = run("study precision");
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.output, HasSubstr("accuracy"));
    EXPECT_EQ(run("study accuracy --quick --tiny").code, 2);
}

// The whole command on the tiny plan: CSV, summary and the plots, and no part files.
TEST(Cli, TinyStudyWritesCsvSummaryAndPlots) {
    const fs::path dir = tempDir("study_tiny");
    const Result r = run("study accuracy --tiny --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string csv = slurp(dir / "study.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 32)
        << "header + 13 runs + 12 of the pressure solvers + 2 Rayleigh drops + 4 shear waves (2 methods, 2 mu)";
    EXPECT_THAT(slurp(dir / "summary.txt"), HasSubstr("halving the error costs"));
    EXPECT_THAT(slurp(dir / "summary.txt"), HasSubstr("average compression DFSPH costs"));
    for (const char* png : {"study.png", "study_stiffness.png", "study_dt.png", "study_spacing.png", "study_kernel.png",
                            "study_boundary.png", "study_surface_step.png", "study_pressure_solver.png", "study_surface_tension.png",
                            "study_viscosity.png"}) {
        const std::string bytes = slurp(dir / png);
        ASSERT_GT(bytes.size(), 1000u) << png;
        EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
    }
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".part");
    fs::remove_all(dir);
}


// sphdemo bench: the scene at its own spacing and at 2^(1/3) coarser and finer, timed, and the fitted
// real-time count (its value is the machine's; the fit itself: Bench.* in app_unit_tests). Writes nothing.
TEST(Cli, BenchTimesThreeResolutionsAndPrintsTheRealTimeCount) {
    const fs::path cwd = tempDir("bench");
    fs::create_directories(cwd);
    const Result r = sph::test::runCommand("cd " + cwd.string() + " && " + SPHDEMO_BIN + " bench splash --seconds 0.1 --threads 1");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("sphdemo bench: splash, 1 thread(s)"));
    EXPECT_THAT(r.output, ::testing::ContainsRegex("5760 +25.00 mm .*\\(the scene's own\\)"));
    EXPECT_THAT(r.output, HasSubstr("31.50 mm")) << "2^(1/3) coarser";
    EXPECT_THAT(r.output, HasSubstr("19.84 mm")) << "2^(1/3) finer";
    EXPECT_THAT(r.output, ::testing::AnyOf(HasSubstr("particles of splash play at real time"), HasSubstr("does not grow")));
    EXPECT_TRUE(fs::is_empty(cwd));
    fs::remove_all(cwd);
}
