#include "app/batch/compare.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numeric>
#include <thread>

#include <CLI/CLI.hpp>

#include "app/cli/cli_failure.hpp"
#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>
#include <omp.h>

#include "app/runtime/assets.hpp"
#include "app/runtime/egl_context.hpp"
#include "app/record/frame_recorder.hpp"
#include "app/ui/panel.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "app/window/window.hpp"
#include "render/renderer.hpp"
#include "sim/io/atomic_file.hpp"

namespace sph::app {

namespace fs = std::filesystem;

std::string settingsText(const std::vector<std::string>& sets) {
    if (sets.empty()) return "the scene as it is";
    std::string t;
    for (const std::string& s : sets) t += (t.empty() ? "" : ", ") + s;
    return t;
}

void StepCost::push(const Snapshot& s) {
    if (s.steps <= 0) return;
    ms_.push_back(s.msPerStep * s.steps);
    steps_.push_back(s.steps);
    totalMs_ += s.msPerStep * s.steps;
    totalSteps_ += s.steps;
    if (ms_.size() > 30) {
        ms_.pop_front();
        steps_.pop_front();
    }
}

double StepCost::msPerStep() const {
    const int n = std::accumulate(steps_.begin(), steps_.end(), 0);
    return n > 0 ? std::accumulate(ms_.begin(), ms_.end(), 0.0) / n : 0.0;
}

std::vector<std::string> compareLabel(const std::string& settings, const Snapshot& s, double msPerStep) {
    std::vector<std::string> l{settings};
    char b[160];
    std::snprintf(b, sizeof b, "%.3g ms/step  \u00b7  %d steps/frame  \u00b7  %s", msPerStep, s.steps,
                  std::string(methodName(s.params.method)).c_str());
    l.emplace_back(b);
    if (s.quantity != ColorQuantity::Water) {
        std::snprintf(b, sizeof b, "%s %.4g .. %.4g %s", std::string(colorQuantityName(s.quantity)).c_str(), s.rangeMin, s.rangeMax,
                      std::string(colorQuantityUnit(s.quantity)).c_str());
        l.emplace_back(b);
    }
    if (s.stats.compressionAvgPct)
        std::snprintf(b, sizeof b, "compression %.3g %% avg, %.3g %% max", *s.stats.compressionAvgPct, *s.stats.compressionMaxPct);
    else
        std::snprintf(b, sizeof b, "compression: no density stage");
    l.emplace_back(b);
    return l;
}

void shareColorRange(Snapshot& a, Snapshot& b) {
    const float lo = std::min(a.rangeMin, b.rangeMin), hi = std::max(a.rangeMax, b.rangeMax);
    a.rangeMin = b.rangeMin = lo;
    a.rangeMax = b.rangeMax = hi;
}

void drawCompareLabel(const std::vector<std::string>& lines, float x, float y, const char* id) {
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
    ImGui::SetNextWindowBgAlpha(0.72f);
    ImGui::Begin(id, nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                                  ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
    for (std::size_t k = 0; k < lines.size(); ++k) {
        if (k == 0) ImGui::TextColored(ImVec4(1.0f, 0.86f, 0.45f, 1.0f), "%s", lines[k].c_str());
        else ImGui::TextUnformatted(lines[k].c_str());
    }
    ImGui::End();
}

CompareScenes loadCompareScenes(const CompareOptions& o) {
    const fs::path path = resolveScene(o.scene.empty() ? kDefaultScene : o.scene);
    const auto side = [&](const std::vector<std::string>& own, const char* name) {
        std::vector<std::string> all = o.sets;
        all.insert(all.end(), own.begin(), own.end());
        try {
            return loadScene(path, all);
        } catch (const SceneError& e) {
            throw SceneError(std::string(name) + ": " + e.what());
        }
    };
    return {side(o.left, "--left"), side(o.right, "--right")};
}

namespace {

/// One side of a headless compare: its solver, renderer, framebuffer and label.
struct Side {
    std::string settings;
    std::unique_ptr<Solver> solver;
    std::unique_ptr<render::Renderer> renderer;
    std::unique_ptr<render::OffscreenTarget> target;
    Snapshot snap;
    StepCost cost;
    std::vector<std::uint8_t> rgb;
    int width = 0;
};

/// Parses the compare command line into `o`; nullopt + exit code for --help or a bad line.
std::optional<CompareOptions> parseCompare(int argc, char** argv, bool window, int& exitCode) {
    CompareOptions o;
    o.window = window;
    CLI::App app{"sphdemo compare: one scene run twice with different settings, drawn side by side.\n"
                 "  sphdemo compare SCENE --left KEY=VALUE... --right KEY=VALUE... [--frames N] [--size WxH]\n"
                 "                  [--video FILE.mp4] [--out DIR] [--window]\n"
                 "  sphdemo --compare SCENE --left ... --right ...   (the same, in the window)\n"
                 "KEY=VALUE are --set keys (README, \"Scene files\"), e.g. kernel=muller, solver.B=3000, method=dfsph.",
                 "sphdemo compare"};
    sayFailuresInOneLine(app, "sphdemo compare");
    app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    app.add_option("scene", o.scene, "Scene file or shipped scene name (default: the demo's default scene)");
    app.add_option("--left", o.left, "A setting of the left half (repeat for more)")->type_name("KEY=VALUE")
        ->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    app.add_option("--right", o.right, "A setting of the right half (repeat for more)")->type_name("KEY=VALUE")
        ->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    app.add_option("--set", o.sets, "A setting of both halves")->type_name("KEY=VALUE")->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    app.add_option("--frames", o.frames, "Frames to simulate (headless)")->check(CLI::Range(0, 10'000'000))->capture_default_str();
    app.add_option("--fps", o.fps, "Frames per simulated second")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
    std::string size;
    auto* sizeOpt = app.add_option("--size", size, "The whole frame in pixels, WxH (default 1280x720; each half W/2 x H)")->type_name("WxH");
    app.add_option("--video", o.video, "Also write the frames as an H.264 MP4 through ffmpeg")->type_name("FILE.mp4");
    app.add_option("--out", o.out, "Output folder (default: out/<scene name>-compare)");
    app.add_option("--color", o.color, "Colour the particles by: water, speed, density or pressure")
        ->check(CLI::IsMember({"water", "speed", "density", "pressure"}))->capture_default_str();
    app.add_option("--render", o.render, "What is drawn: points, surface or points+surface")
        ->check(CLI::IsMember({"points", "surface", "points+surface"}))->capture_default_str();
    app.add_option("--threads", o.threads, "Solver threads (default: OMP_NUM_THREADS, else all cores)")->check(CLI::Range(1, 256));
    app.add_flag("--same-scale", o.sameScale, "One colour scale for both halves (default: each its own, as its single run draws it)");
    app.add_flag("--window", o.window, "Show the two views live in a window instead of writing frames");
    app.add_option("--quit-after", o.quitAfter, "Window: quit after drawing N frames (0: run until closed)")->check(CLI::Range(0, 100'000'000));
    app.add_flag("--paused", o.paused, "Window: start paused");
    app.add_option("--press", o.press, "Window: press KEY at drawn frame N (space, S, R, P, V, Esc), e.g. P@30")->type_name("KEY@N")
        ->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    try {
        app.parse(argc, argv);
        if (sizeOpt->count() > 0) {
            int w = 0, h = 0;
            char tail = 0;
            if (std::sscanf(size.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 32 || h < 16 || w > 8192 || h > 8192)
                throw CLI::ValidationError("--size", "'" + size + "' is not WxH with 32 <= W <= 8192, 16 <= H <= 8192 (e.g. 1280x720)");
            o.width = w;
            o.height = h;
        }
        for (const std::string& k : o.press) {
            const auto at = k.rfind('@');
            const std::string key = at == std::string::npos ? "" : k.substr(0, at);
            const bool known = key == "space" || key == "S" || key == "R" || key == "P" || key == "V" || key == "Esc";
            if (!known || at + 1 >= k.size() || k.find_first_not_of("0123456789", at + 1) != std::string::npos)
                throw CLI::ValidationError("--press", "'" + k + "' is not KEY@FRAME with KEY one of space, S, R, P, V, Esc");
        }
        if (o.left.empty() && o.right.empty())
            throw CLI::ValidationError("--left/--right", "give at least one setting to compare, e.g. --left kernel=cubic_spline --right kernel=muller");
        for (const auto* list : {&o.left, &o.right, &o.sets})
            for (const std::string& kv : *list)
                if (kv.find('=') == std::string::npos || kv.front() == '=')
                    throw CLI::ValidationError("--left/--right/--set", "'" + kv + "' is not KEY=VALUE (e.g. solver.B=3000)");
        if (!o.out.empty()) {
            std::error_code ec;
            const auto st = fs::status(o.out, ec);
            if (!ec && fs::exists(st) && !fs::is_directory(st))
                throw CLI::ValidationError("--out", "'" + o.out + "' exists and is not a folder; allowed: a folder, or a path to create one at");
        }
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        exitCode = rc == 0 ? 0 : 2;
        return std::nullopt;
    }
    return o;
}

int runHeadlessCompare(const CompareOptions& o, CompareScenes scenes) {
    std::string err;
    std::unique_ptr<EglContext> egl = EglContext::create(err);
    if (!egl) {
        std::cerr << "sphdemo compare: cannot render headless: " << err << "\n";
        return 1;
    }
    if (!o.video.empty() && !ffmpegAvailable()) {
        std::cerr << "sphdemo compare: " << ffmpegMissingMessage() << "\n";
        return 1;
    }
    const render::OrbitCamera camera = sceneCamera(scenes.left);  // both halves: the same camera
    ViewSettings view;
    view.quantity = colorQuantityFromName(o.color).value_or(ColorQuantity::Speed);
    view.mode = renderModeFromName(o.render).value_or(RenderMode::Points);
    const SurfaceSettings surfaceSettings{showsSurface(view.mode), 0.0f, 0.5f, 0.0f};
    Side sides[2];
    const Scene* sceneOf[2] = {&scenes.left, &scenes.right};
    sides[0].settings = settingsText(o.left);
    sides[1].settings = settingsText(o.right);
    sides[0].width = o.width / 2;
    sides[1].width = o.width - o.width / 2;
    try {
        for (int k = 0; k < 2; ++k) {
            const Scene& sc = *sceneOf[k];
            sides[k].renderer = std::make_unique<render::Renderer>(sc.domain.min, sc.domain.max, sc.particleCount());
            sides[k].target = std::make_unique<render::OffscreenTarget>(sides[k].width, o.height);
        }
    } catch (const render::GlError& e) {
        std::cerr << "sphdemo compare: " << e.what() << "\n";
        return 1;
    }
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    setupImGuiStyle(std::max(1.0f, o.height / 720.0f));
    struct ImGuiEnd {
        ~ImGuiEnd() {
            ImGui_ImplOpenGL3_Shutdown();
            ImGui::DestroyContext();
        }
    };
    if (!ImGui_ImplOpenGL3_Init("#version 330")) {
        ImGui::DestroyContext();
        std::cerr << "sphdemo compare: the ImGui OpenGL3 backend did not start\n";
        return 1;
    }
    const ImGuiEnd imguiEnd;

    const fs::path dir = o.out.empty() ? fs::path("out") / (scenes.left.folderName() + "-compare") : fs::path(o.out);
    std::unique_ptr<FrameRecorder> pngs = FrameRecorder::pngSequence(dir, 0, err);
    if (!pngs) {
        std::cerr << "sphdemo compare: " << err << "\n";
        return 1;
    }
    std::unique_ptr<FrameRecorder> video;
    if (!o.video.empty()) {
        video = FrameRecorder::video(o.video, o.width, o.height, o.fps, err);
        if (!video) {
            pngs->finish();
            std::cerr << "sphdemo compare: " << err << "\n";
            return 1;
        }
    }
    const fs::path csvPath = dir / "compare.csv";
    PartFile csvFile;  // compare.csv.part until the run ends (never a truncated compare.csv)
    if (const std::string e = csvFile.open(csvPath); !e.empty()) {
        pngs->finish();
        if (video) video->finish();
        std::cerr << "sphdemo compare: " << e << "\n";
        return 1;
    }
    std::FILE* csv = csvFile.get();
    std::fprintf(csv, "frame,time_s");
    for (const char* s : {"left", "right"})
        std::fprintf(csv, ",%s_steps,%s_ms_step,%s_compression_avg_pct,%s_compression_max_pct,%s_particles,%s_color_min,%s_color_max", s, s,
                     s, s, s, s, s);
    std::fprintf(csv, "\n");
    for (int k = 0; k < 2; ++k) {
        sides[k].solver = std::make_unique<Solver>(sceneOf[k]->setup());
        sides[k].solver->prime();
    }
    surface::ScalarGrid grid;
    const auto finish = [&](const std::string& what, int rc) {
        if (rc == 3) {
            if (const std::string e = csvFile.commit(); !e.empty()) std::cerr << "sphdemo compare: " << e << "\n";
        } else {
            csvFile.discard();
        }
        pngs->finish();
        if (video) video->finish();
        if (!what.empty()) std::cerr << "sphdemo compare: " << what << "\n";
        return rc;
    };
    std::vector<std::uint8_t> frame(3 * static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height));
    for (int f = 0; f <= o.frames; ++f) {
        for (int k = 0; k < 2; ++k) {
            Side& s = sides[k];
            int steps = 0;
            if (f > 0) {
                s.solver->resetTimers();
                steps = s.solver->advance(1.0 / o.fps);
                if (s.solver->failed())
                    return finish(std::string(k == 0 ? "the left" : "the right") + " side blew up in frame " + std::to_string(f) + ": " +
                                      s.solver->failure(),
                                  3);
            }
            if (surfaceSettings.enabled) computeSurface(*s.solver, surfaceSettings, grid, s.snap);
            fillSnapshot(*s.solver, view.quantity, f, steps, 1, s.snap);
            s.cost.push(s.snap);
        }
        if (o.sameScale) shareColorRange(sides[0].snap, sides[1].snap);
        for (int k = 0; k < 2; ++k) {
            Side& s = sides[k];
            s.target->bind();
            uploadSnapshot(*s.renderer, s.snap, view);
            drawSnapshot(*s.renderer, camera, s.snap, view, sceneOf[k]->params.spacing, s.width, o.height);
            ImGuiIO& io = ImGui::GetIO();
            io.DisplaySize = ImVec2(static_cast<float>(s.width), static_cast<float>(o.height));
            io.DeltaTime = static_cast<float>(1.0 / o.fps);
            const std::vector<std::string> label = compareLabel(s.settings, s.snap, s.cost.msPerStep());
            // twice on the first frame: ImGui sizes an auto-resized window in the frame before it draws it
            for (int pass = f == 0 ? 0 : 1; pass < 2; ++pass) {
                ImGui_ImplOpenGL3_NewFrame();
                ImGui::NewFrame();
                drawCompareLabel(label, 8.0f, 8.0f, k == 0 ? "left" : "right");
                ImGui::Render();
            }
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            render::readPixelsUpright(s.width, o.height, s.rgb);
            // into its half of the whole frame
            const std::size_t row = 3 * static_cast<std::size_t>(o.width), half = 3 * static_cast<std::size_t>(s.width);
            const std::size_t x0 = k == 0 ? 0 : 3 * static_cast<std::size_t>(sides[0].width);
            for (int y = 0; y < o.height; ++y)
                std::copy_n(s.rgb.data() + half * static_cast<std::size_t>(y), half, frame.data() + row * static_cast<std::size_t>(y) + x0);
        }
        std::fprintf(csv, "%d,%.6f", f, f / o.fps);
        for (const Side& s : sides) {
            const FrameStats& st = s.snap.stats;
            std::fprintf(csv, ",%d,%.4f,%s,%s,%zu,%.6g,%.6g", s.snap.steps, s.snap.msPerStep,
                         st.compressionAvgPct ? std::to_string(*st.compressionAvgPct).c_str() : "",
                         st.compressionMaxPct ? std::to_string(*st.compressionMaxPct).c_str() : "", st.particles, s.snap.rangeMin,
                         s.snap.rangeMax);
        }
        std::fprintf(csv, "\n");
        if (std::fflush(csv) != 0 || std::ferror(csv)) return finish("cannot write " + csvPath.string() + ": " + std::strerror(errno), 1);
        while (!pngs->hasRoom() || (video && !video->hasRoom())) {
            if (pngs->failed()) return finish(pngs->error(), 1);
            if (video && video->failed()) return finish(video->error(), 1);
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        if (video) video->push(frame, o.width, o.height);
        pngs->push(frame, o.width, o.height);
    }
    std::string e = pngs->finish();
    if (video) {
        const std::string ve = video->finish();
        if (e.empty()) e = ve;
    }
    if (const std::string ce = csvFile.commit(); !ce.empty() && e.empty()) e = ce;
    if (!e.empty()) {
        std::cerr << "sphdemo compare: " << e << "\n";
        return 1;
    }
    std::printf("sphdemo compare: %s, %d frames -> %s (%d PNG frames %dx%d%s)\n", scenes.left.name.c_str(), o.frames, dir.string().c_str(),
                pngs->framesWritten(), o.width, o.height, video ? (", video " + o.video).c_str() : "");
    for (int k = 0; k < 2; ++k) {
        const Side& s = sides[k];
        const double simS = o.frames / o.fps;
        std::printf("  %-5s %s: %.3g ms/step, %.1f steps/frame, %.4g ms of solver per simulated s\n", k == 0 ? "left" : "right",
                    s.settings.c_str(), s.cost.totalSteps() > 0 ? s.cost.totalMs() / s.cost.totalSteps() : 0.0,
                    o.frames > 0 ? static_cast<double>(s.cost.totalSteps()) / o.frames : 0.0, simS > 0 ? s.cost.totalMs() / simS : 0.0);
    }
    return 0;
}

}  // namespace

int runCompareCommand(int argc, char** argv, bool window) {
    int exitCode = 0;
    const std::optional<CompareOptions> o = parseCompare(argc, argv, window, exitCode);
    if (!o) return exitCode;
    if (o->threads > 0) omp_set_num_threads(o->threads);
    CompareScenes scenes;
    try {
        scenes = loadCompareScenes(*o);
    } catch (const SceneError& e) {
        std::cerr << "sphdemo compare: " << e.what() << "\n";
        return 2;
    }
    if (!o->window) return runHeadlessCompare(*o, std::move(scenes));
    Options w;
    w.width = o->width;
    w.height = o->height;
    w.fps = o->fps;
    w.color = o->color;
    w.render = o->render;
    w.quitAfter = o->quitAfter;
    w.paused = o->paused;
    w.video = o->video;
    w.out = o->out;
    w.press = o->press;
    w.sameScale = o->sameScale;
    CompareView view{scenes.right, settingsText(o->left), settingsText(o->right)};
    return runWindow(w, scenes.left, &view);
}

}  // namespace sph::app
