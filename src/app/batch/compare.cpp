// `sphdemo compare`: the same scene run twice with different settings, drawn side by side and labelled
// with what each costs and buys; headless it writes the frames and compare.csv, `--window` shows it live.
#include "app/batch/compare.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>


#include "app/record/frame_recorder.hpp"
#include "app/runtime/assets.hpp"
#include "app/runtime/offscreen.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "app/ui/panel.hpp"
#include "app/window/window.hpp"
#include "render/renderer.hpp"
#include "sim/io/atomic_file.hpp"

namespace sph::app {

namespace fs = std::filesystem;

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
    const Scene* scene = nullptr;
    std::string settings;
    std::unique_ptr<Solver> solver;
    std::unique_ptr<render::Renderer> renderer;
    std::unique_ptr<render::OffscreenTarget> target;
    Snapshot snap;
    StepCost cost;
    std::vector<std::uint8_t> rgb;
    int width = 0;
};

/// A headless compare: both sides' solvers, the frames written side by side, compare.csv.
class CompareRun {
public:
    CompareRun(const CompareOptions& o, CompareScenes scenes) : o_(o), scenes_(std::move(scenes)), camera_(sceneCamera(scenes_.left)) {
        view_.quantity = colorQuantityFromName(o.color).value_or(ColorQuantity::Speed);
        view_.mode = renderModeFromName(o.render).value_or(RenderMode::Points);
        for (int k = 0; k < 2; ++k) {
            views_[k] = view_;
            const std::string& own = k == 0 ? o.leftRender : o.rightRender;
            if (!own.empty()) views_[k].mode = renderModeFromName(own).value_or(view_.mode);
        }
        surface_ = {showsSurface(views_[0].mode) || showsSurface(views_[1].mode), 0.0f, 0.5f, 0.0f};
        sides_[0].scene = &scenes_.left;
        sides_[1].scene = &scenes_.right;
        const auto label = [](const std::vector<std::string>& sets, const std::string& render) {
            return settingsText(render.empty() ? sets : [&] {
                std::vector<std::string> v = sets;
                v.push_back("render=" + render);
                return v;
            }());
        };
        sides_[0].settings = label(o.left, o.leftRender);
        sides_[1].settings = label(o.right, o.rightRender);
        sides_[0].width = o.width / 2;
        sides_[1].width = o.width - o.width / 2;
        dir_ = o.out.empty() ? fs::path("out") / (scenes_.left.folderName() + "-compare") : fs::path(o.out);
    }

    int run() {
        if (const int rc = prepare(); rc != 0) return rc;
        for (Side& s : sides_) {
            s.solver = std::make_unique<Solver>(s.scene->setup());
            s.solver->prime();
        }
        frame_.assign(3 * static_cast<std::size_t>(o_.width) * static_cast<std::size_t>(o_.height), 0);
        for (int f = 0; f <= o_.frames; ++f) {
            for (int k = 0; k < 2; ++k)
                if (!advance(sides_[k], f))
                    return finish(std::string(k == 0 ? "the left" : "the right") + " side blew up in frame " + std::to_string(f) + ": " +
                                      sides_[k].solver->failure(),
                                  3);
            if (o_.sameScale) shareColorRange(sides_[0].snap, sides_[1].snap);
            for (int k = 0; k < 2; ++k) draw(k, f);
            if (!writeRow(f)) return finish("cannot write " + (dir_ / "compare.csv").string() + ": " + std::strerror(errno), 1);
            while (!pngs_->hasRoom() || (video_ && !video_->hasRoom())) {
                if (pngs_->failed()) return finish(pngs_->error(), 1);
                if (video_ && video_->failed()) return finish(video_->error(), 1);
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
            }
            if (video_) video_->push(frame_, o_.width, o_.height);
            pngs_->push(frame_, o_.width, o_.height);
        }
        return done();
    }

private:
    int say(const std::string& what) const {
        std::cerr << "sphdemo compare: " << what << "\n";
        return 1;
    }

    /// The drawing, the recorders and compare.csv (its header), before the first step; 0 or 1.
    int prepare() {
        if (const std::string err = session_.start(true, std::max(1.0f, o_.height / 720.0f)); !err.empty()) {
            if (err.find("ImGui") != std::string::npos) return say(err);
            return say("cannot render headless: " + err);
        }
        if (!o_.video.empty() && !ffmpegAvailable()) return say(ffmpegMissingMessage());
        try {
            for (Side& s : sides_) {
                s.renderer = std::make_unique<render::Renderer>(s.scene->domain.min, s.scene->domain.max, s.scene->particleCount());
                s.target = std::make_unique<render::OffscreenTarget>(s.width, o_.height);
            }
        } catch (const render::GlError& e) {
            return say(e.what());
        }
        std::string err;
        pngs_ = FrameRecorder::pngSequence(dir_, 0, err);
        if (!pngs_) return say(err);
        if (!o_.video.empty()) {
            video_ = FrameRecorder::video(o_.video, o_.width, o_.height, o_.fps, err);
            if (!video_) {
                pngs_->finish();
                return say(err);
            }
        }
        // compare.csv.part until the run ends (never a truncated compare.csv)
        if (const std::string e = csvFile_.open(dir_ / "compare.csv"); !e.empty()) {
            pngs_->finish();
            if (video_) video_->finish();
            return say(e);
        }
        std::FILE* csv = csvFile_.get();
        std::fprintf(csv, "frame,time_s");
        for (const char* s : {"left", "right"})
            std::fprintf(csv, ",%s_steps,%s_ms_step,%s_compression_avg_pct,%s_compression_max_pct,%s_particles,%s_color_min,%s_color_max", s, s,
                         s, s, s, s, s);
        std::fprintf(csv, "\n");
        return 0;
    }

    /// Frame f of one side (frame 0: its initial state); false when it blew up.
    bool advance(Side& s, int f) {
        int steps = 0;
        if (f > 0) {
            s.solver->resetTimers();
            steps = s.solver->advance(1.0 / o_.fps);
            if (s.solver->failed()) return false;
        }
        if (surface_.enabled && showsSurface(views_[&s == &sides_[0] ? 0 : 1].mode)) computeSurface(*s.solver, surface_, grid_, s.snap);
        fillSnapshot(*s.solver, view_.quantity, f, steps, 1, s.snap);
        s.cost.push(s.snap);
        return true;
    }

    /// Side k drawn with its label and copied into its half of the whole frame.
    void draw(int k, int f) {
        Side& s = sides_[k];
        s.target->bind();
        uploadSnapshot(*s.renderer, s.snap, views_[k]);
        drawSnapshot(*s.renderer, camera_, s.snap, views_[k], s.scene->params.spacing, s.width, o_.height);
        const std::vector<std::string> label = compareLabel(s.settings, s.snap, s.cost.msPerStep());
        session_.imguiFrame(s.width, o_.height, 1.0 / o_.fps, f == 0, [&] { drawCompareLabel(label, 8.0f, 8.0f, k == 0 ? "left" : "right"); });
        render::readPixelsUpright(s.width, o_.height, s.rgb);
        const std::size_t row = 3 * static_cast<std::size_t>(o_.width), half = 3 * static_cast<std::size_t>(s.width);
        const std::size_t x0 = k == 0 ? 0 : 3 * static_cast<std::size_t>(sides_[0].width);
        for (int y = 0; y < o_.height; ++y)
            std::copy_n(s.rgb.data() + half * static_cast<std::size_t>(y), half, frame_.data() + row * static_cast<std::size_t>(y) + x0);
    }

    bool writeRow(int f) {
        std::FILE* csv = csvFile_.get();
        std::fprintf(csv, "%d,%.6f", f, f / o_.fps);
        for (const Side& s : sides_) {
            const FrameStats& st = s.snap.stats;
            std::fprintf(csv, ",%d,%.4f,%s,%s,%zu,%.6g,%.6g", s.snap.steps, s.snap.msPerStep,
                         st.compressionAvgPct ? std::to_string(*st.compressionAvgPct).c_str() : "",
                         st.compressionMaxPct ? std::to_string(*st.compressionMaxPct).c_str() : "", st.particles, s.snap.rangeMin, s.snap.rangeMax);
        }
        std::fprintf(csv, "\n");
        return std::fflush(csv) == 0 && !std::ferror(csv);
    }

    /// A run that stopped: compare.csv kept when a side blew up (rc 3: the record up to it is whole), else dropped.
    int finish(const std::string& what, int rc) {
        if (rc == 3) {
            if (const std::string e = csvFile_.commit(); !e.empty()) std::cerr << "sphdemo compare: " << e << "\n";
        } else {
            csvFile_.discard();
        }
        pngs_->finish();
        if (video_) video_->finish();
        if (!what.empty()) std::cerr << "sphdemo compare: " << what << "\n";
        return rc;
    }

    int done() {
        std::string e = pngs_->finish();
        if (video_) {
            const std::string ve = video_->finish();
            if (e.empty()) e = ve;
        }
        if (const std::string ce = csvFile_.commit(); !ce.empty() && e.empty()) e = ce;
        if (!e.empty()) return say(e);
        std::printf("sphdemo compare: %s, %d frames -> %s (%d PNG frames %dx%d%s)\n", scenes_.left.name.c_str(), o_.frames, dir_.string().c_str(),
                    pngs_->framesWritten(), o_.width, o_.height, video_ ? (", video " + o_.video).c_str() : "");
        for (int k = 0; k < 2; ++k) {
            const Side& s = sides_[k];
            const double simS = o_.frames / o_.fps;
            std::printf("  %-5s %s: %.3g ms/step, %.1f steps/frame, %.4g ms of solver per simulated s\n", k == 0 ? "left" : "right",
                        s.settings.c_str(), s.cost.totalSteps() > 0 ? s.cost.totalMs() / s.cost.totalSteps() : 0.0,
                        o_.frames > 0 ? static_cast<double>(s.cost.totalSteps()) / o_.frames : 0.0, simS > 0 ? s.cost.totalMs() / simS : 0.0);
        }
        return 0;
    }

    const CompareOptions& o_;
    CompareScenes scenes_;
    const render::OrbitCamera camera_;  // both halves: the same camera
    ViewSettings view_;
    ViewSettings views_[2];  ///< each side's: view_ with its own render=MODE
    SurfaceSettings surface_;
    fs::path dir_;
    OffscreenSession session_;
    Side sides_[2];
    std::unique_ptr<FrameRecorder> pngs_, video_;
    PartFile csvFile_;
    surface::ScalarGrid grid_;
    std::vector<std::uint8_t> frame_;
};

}  // namespace

int runCompare(const CompareOptions& o) {
    CompareScenes scenes;
    try {
        scenes = loadCompareScenes(o);
    } catch (const SceneError& e) {
        std::cerr << "sphdemo compare: " << e.what() << "\n";
        return 2;
    }
    if (!o.window) return CompareRun(o, std::move(scenes)).run();
    Options w;
    w.width = o.width;
    w.height = o.height;
    w.fps = o.fps;
    w.color = o.color;
    w.render = o.render;
    w.quitAfter = o.quitAfter;
    w.paused = o.paused;
    w.video = o.video;
    w.out = o.out;
    w.press = o.press;
    w.sameScale = o.sameScale;
    const CompareView view{scenes.right, settingsText(o.left), settingsText(o.right)};
    return runWindow(w, scenes.left, &view);
}

}  // namespace sph::app
