// Google Benchmark of the drawing side on this machine's GL (llvmpipe here): the per-frame upload of
// the particle buffer in float and half-float positions, drawing the particles, reading a frame back
// and encoding it as PNG (what recording costs per frame), and the water mode by pass and resolution. Needs an EGL context; prints what it measured.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <glad/gl.h>

#include "app/runtime/egl_context.hpp"
#include "app/record/frame_recorder.hpp"
#include "render/camera.hpp"
#include "render/half_float.hpp"
#include "render/renderer.hpp"

using namespace sph;

namespace {

std::unique_ptr<app::EglContext> gContext;

/// A jittered lattice of n particles in the lecture's 1 m box (positions as the solver would hand them over).
void particles(std::size_t n, std::vector<glm::vec3>& pos, std::vector<float>& scalar) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> j(-0.002f, 0.002f);
    const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
    pos.clear();
    scalar.clear();
    for (int i = 0; i < side && pos.size() < n; ++i)
        for (int k = 0; k < side && pos.size() < n; ++k)
            for (int m = 0; m < side && pos.size() < n; ++m) {
                pos.emplace_back(-0.36f + 0.018f * i + j(rng), -0.36f + 0.018f * k + j(rng), 0.009f + 0.018f * m + j(rng));
                scalar.push_back(static_cast<float>(m) / side);
            }
}

/// The lecture's camera on a w x h frame.
render::FrameView lectureView(int w, int h) {
    const render::OrbitCamera cam({1.0f, 2.0f, 1.5f}, {0.0f, 0.0f, 0.25f}, {0.0f, 0.0f, 1.0f}, 45.0f);
    render::FrameView v;
    v.width = w;
    v.height = h;
    v.view = cam.view();
    v.projection = cam.projection(static_cast<float>(w) / h);
    return v;
}

void upload(benchmark::State& state, render::PositionFormat format) {
    const auto n = static_cast<std::size_t>(state.range(0));
    std::vector<glm::vec3> pos;
    std::vector<float> scalar;
    particles(n, pos, scalar);
    render::Renderer r({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 1.0f}, n);
    r.setPositionFormat(format);
    r.uploadParticles(pos, scalar);
    glFinish();
    for (auto _ : state) {
        r.uploadParticles(pos, scalar);
        glFinish();  // the copy into the buffer is done, not just queued
    }
    const double bytes = static_cast<double>(n) * ((format == render::PositionFormat::Half16 ? 8 : 12) + 4);
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
    state.counters["bytes_per_particle"] = bytes / static_cast<double>(n);
}

void packHalf(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    std::vector<glm::vec3> pos;
    std::vector<float> scalar;
    particles(n, pos, scalar);
    std::vector<std::uint16_t> out;
    for (auto _ : state) {
        render::packHalfPositions(pos, glm::vec3(0.0f, 0.0f, 0.5f), out);
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}

void draw(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const int w = 1280, h = 720;
    std::vector<glm::vec3> pos;
    std::vector<float> scalar;
    particles(n, pos, scalar);
    render::Renderer r({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 1.0f}, n);
    r.uploadParticles(pos, scalar);
    render::OffscreenTarget target(w, h);
    target.bind();
    const render::FrameView v = lectureView(w, h);
    render::ParticleStyle style;
    style.radius_m = 0.009f;
    for (auto _ : state) {
        r.draw(v, style);
        glFinish();
    }
    state.counters["particles"] = static_cast<double>(n);
}

/// The water mode at 1280x720 with its passes at 1/divisor: the frame, and each pass's share (the
/// counters, ms; timed with a glFinish after each pass, which the frame itself does not need).
void drawWater(benchmark::State& state, int divisor) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const int w = 1280, h = 720;
    std::vector<glm::vec3> pos;
    std::vector<float> scalar;
    particles(n, pos, scalar);
    render::Renderer r({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 1.0f}, n);
    r.uploadParticles(pos, scalar);
    render::OffscreenTarget target(w, h);
    target.bind();
    const render::FrameView v = lectureView(w, h);
    render::ParticleStyle style;
    style.water = true;
    style.radius_m = 0.009f;
    style.look.spacing_m = 0.018f;
    style.look.divisor = divisor;
    render::FrameContent content;
    content.water = true;
    r.draw(v, style, content);
    glFinish();
    for (auto _ : state) {
        r.draw(v, style, content);
        glFinish();
    }
    r.setProfiling(true);
    render::WaterTimings sum;
    constexpr int kProfiled = 5;
    for (int k = 0; k < kProfiled; ++k) {
        r.draw(v, style, content);
        const render::WaterTimings& t = r.waterTimings();
        sum.scene += t.scene / kProfiled;
        sum.depth += t.depth / kProfiled;
        sum.thickness += t.thickness / kProfiled;
        sum.filter += t.filter / kProfiled;
        sum.shade += t.shade / kProfiled;
    }
    state.counters["particles"] = static_cast<double>(n);
    state.counters["ms_scene"] = sum.scene;
    state.counters["ms_depth"] = sum.depth;
    state.counters["ms_thickness"] = sum.thickness;
    state.counters["ms_filter"] = sum.filter;
    state.counters["ms_shade"] = sum.shade;
}

void readback(benchmark::State& state, bool png) {
    const int w = 1280, h = 720;
    render::Renderer r({-0.5f, -0.5f, 0.0f}, {0.5f, 0.5f, 1.0f}, 5760);
    std::vector<glm::vec3> pos;
    std::vector<float> scalar;
    particles(5760, pos, scalar);
    r.uploadParticles(pos, scalar);
    render::OffscreenTarget target(w, h);
    target.bind();
    const render::FrameView v = lectureView(w, h);
    r.draw(v, {});
    std::vector<std::uint8_t> rgb;
    const auto file = std::filesystem::temp_directory_path() / "sphdemo_bench_frame.png";
    for (auto _ : state) {
        render::readPixelsUpright(w, h, rgb);
        if (png) {
            const std::string err = app::writePng(file, w, h, rgb);
            if (!err.empty()) state.SkipWithError(err.c_str());
        }
    }
    std::error_code ec;
    std::filesystem::remove(file, ec);
}

}  // namespace

int main(int argc, char** argv) {
    std::string err;
    gContext = app::EglContext::create(err);
    if (!gContext) {
        std::fprintf(stderr, "renderbench: no EGL context: %s\n", err.c_str());
        // 77: ctest reports a skip, except where GL is required (CI on a machine with Mesa EGL).
        const char* require = std::getenv("SPHDEMO_REQUIRE_GL");
        return require && std::string(require) == "1" ? 1 : 77;
    }
    std::printf("renderbench: %s\n", gContext->describe().c_str());
    for (long n : {5760L, 64000L}) {
        benchmark::RegisterBenchmark("Upload/Float32", upload, render::PositionFormat::Float32)->Arg(n)->Unit(benchmark::kMicrosecond)->UseRealTime();
        benchmark::RegisterBenchmark("Upload/Half16", upload, render::PositionFormat::Half16)->Arg(n)->Unit(benchmark::kMicrosecond)->UseRealTime();
        benchmark::RegisterBenchmark("PackHalf", packHalf)->Arg(n)->Unit(benchmark::kMicrosecond)->UseRealTime();
        benchmark::RegisterBenchmark("Draw/Points/1280x720", draw)->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark("Draw/Water/1280x720/full", drawWater, 1)->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark("Draw/Water/1280x720/half", drawWater, 2)->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark("Draw/Water/1280x720/quarter", drawWater, 4)->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
    }
    benchmark::RegisterBenchmark("Readback/1280x720", readback, false)->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark("ReadbackAndPng/1280x720", readback, true)->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    gContext.reset();
    return 0;
}
