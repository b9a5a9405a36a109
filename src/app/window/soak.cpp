#include "app/window/soak.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <imgui.h>

namespace sph::app {

std::vector<EffectParam> soakParams() {
    std::vector<EffectParam> v;
    for (const EffectParam& p : effectParams())
        if (p.spec->panel.shown) v.push_back(p);
    return v;
}

namespace {

std::atomic<std::size_t> imguiBytes{0};
constexpr std::size_t kSizePrefix = alignof(std::max_align_t);  // each block's size, before it

void* imguiAlloc(std::size_t n, void*) {
    auto* p = static_cast<unsigned char*>(std::malloc(n + kSizePrefix));
    if (p == nullptr) return nullptr;
    std::memcpy(p, &n, sizeof n);
    imguiBytes += n;
    return p + kSizePrefix;
}

void imguiFree(void* block, void*) {
    if (block == nullptr) return;
    unsigned char* p = static_cast<unsigned char*>(block) - kSizePrefix;
    std::size_t n = 0;
    std::memcpy(&n, p, sizeof n);
    imguiBytes -= n;
    std::free(p);
}

/// " Pa s": the unit of a Param action's parameter, after a space ("" for a dimensionless one).
std::string unitOf(const SoakAction& a) {
    const std::vector<EffectParam> ps = soakParams();
    const auto k = static_cast<std::size_t>(a.index);
    std::string unit;
    if (k < ps.size() && !ps[k].spec->unit.empty()) unit.append(" ").append(ps[k].spec->unit);
    return unit;
}

}  // namespace

void countImGuiMemory() { ImGui::SetAllocatorFunctions(imguiAlloc, imguiFree); }

std::size_t imguiMemoryInUse() { return imguiBytes.load(); }

std::string describe(const SoakAction& a) {
    char b[160];
    switch (a.kind) {
        case SoakAction::Kind::H: std::snprintf(b, sizeof b, "h -> %.3g spacings", a.value); break;
        case SoakAction::Kind::B: std::snprintf(b, sizeof b, "B -> %.3g Pa", a.value); break;
        case SoakAction::Kind::Param: std::snprintf(b, sizeof b, "%s -> %.3g%s", a.name.c_str(), a.value, unitOf(a).c_str()); break;
        case SoakAction::Kind::Dt: std::snprintf(b, sizeof b, "dt -> %.3g ms", 1e3 * a.value); break;
        case SoakAction::Kind::Kernel: std::snprintf(b, sizeof b, "kernel %d", a.index); break;
        case SoakAction::Kind::Method: std::snprintf(b, sizeof b, "method %d", a.index); break;
        case SoakAction::Kind::Walls: std::snprintf(b, sizeof b, "walls %d", a.index); break;
        case SoakAction::Kind::Effect: std::snprintf(b, sizeof b, "toggle effect %d", a.index); break;
        case SoakAction::Kind::Reset: std::snprintf(b, sizeof b, "reset"); break;
        case SoakAction::Kind::Spacing: std::snprintf(b, sizeof b, "spacing x%.3g", a.value); break;
        case SoakAction::Kind::Scene: std::snprintf(b, sizeof b, "scene %s", a.name.c_str()); break;
        case SoakAction::Kind::Record: std::snprintf(b, sizeof b, "record on/off"); break;
        case SoakAction::Kind::Screenshot: std::snprintf(b, sizeof b, "screenshot"); break;
        case SoakAction::Kind::Pause: std::snprintf(b, sizeof b, "pause/run"); break;
        case SoakAction::Kind::Push: std::snprintf(b, sizeof b, "push"); break;
        case SoakAction::Kind::Pin: std::snprintf(b, sizeof b, "pin particle %d", a.index); break;
        case SoakAction::Kind::Home: std::snprintf(b, sizeof b, "home"); break;
    }
    return b;
}

namespace {
SoakAction act(SoakAction::Kind k, double value = 0.0, int index = 0, std::string name = "") {
    SoakAction a;
    a.kind = k;
    a.value = value;
    a.index = index;
    a.name = std::move(name);
    return a;
}
}  // namespace

SoakPlan::SoakPlan(std::uint64_t seed, std::vector<std::string> scenes) : rng_(seed), scenes_(std::move(scenes)) {}

template <class Slider>
SoakAction SoakPlan::paramAction(const Slider& slider) {
    // one of the panel's effect sliders, drawn in its range: a logarithmic one from 0 reaches its small
    // values half the time (a thousandth of the draw), as the slider's own scale does
    const std::vector<EffectParam> ps = soakParams();
    if (ps.empty()) return act(SoakAction::Kind::Reset);
    const int k = pick(static_cast<int>(ps.size()));
    const ParamSpec& s = *ps[static_cast<std::size_t>(k)].spec;
    const double lo = s.panel.min, hi = s.panel.max;
    double v = 0.0;
    switch (s.kind) {
        case ParamKind::Number:
            v = s.panel.logarithmic && lo <= 0.0 ? slider(lo, hi, false) * (pick(2) ? 1.0 : 1e-3) : slider(lo, hi, s.panel.logarithmic);
            break;
        case ParamKind::Integer: v = std::round(slider(lo, hi, s.panel.logarithmic)); break;
        case ParamKind::Boolean: v = pick(2); break;
        case ParamKind::Choice: v = pick(static_cast<int>(s.choices.size())); break;
    }
    return act(SoakAction::Kind::Param, v, k, std::string(s.label()));
}

double SoakPlan::uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
int SoakPlan::pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }

std::vector<SoakAction> SoakPlan::at(int frame) {
    using K = SoakAction::Kind;
    // first a tour: every scene at its finest spacing of the walk, so the buffers that keep their
    // largest size (the renderer's, the snapshots') have it before memory is first sampled at home;
    // in its last scene every drawing and writing path once (a recording, a screenshot, a pinned
    // particle, the mouse force): their first use allocates what they keep (the recorder's thread and
    // encoder, the driver's compiled shader variants), which under load once fell after warm-up
    const int tour = 2 * static_cast<int>(scenes_.size());
    if (frame < tour * kActionEvery) {
        if (frame % kActionEvery != 0) return {};
        const int k = frame / kActionEvery;
        if (k % 2 == 0) {
            std::vector<SoakAction> v{act(K::Scene, 0.0, 0, scenes_[static_cast<std::size_t>(k / 2)])};
            if (k == tour - 2) {
                v.push_back(act(K::Record));
                v.push_back(act(K::Pin, 0.0, 0));
            }
            return v;
        }
        if (k == tour - 1) return {act(K::Spacing, 0.8), act(K::Push, 0.2), act(K::Screenshot)};
        return {act(K::Spacing, 0.8)};
    }
    if (frame > 0 && frame % kHomeEvery == 0) return {act(K::Home)};
    // the frames after a return home are left alone: the memory is sampled there
    if (frame % kHomeEvery < 4 * kActionEvery || frame % kActionEvery != 0) return {};
    SoakAction a;
    // sliders go to their ends a third of the time, anywhere between otherwise (log scales)
    const auto slider = [&](double lo, double hi, bool log) {
        const int r = pick(6);
        if (r == 0) return lo;
        if (r == 1) return hi;
        return log ? std::exp(uniform(std::log(lo), std::log(hi))) : uniform(lo, hi);
    };
    // a new particle set (9: spacing, 10: scene) a third as often as the rest: the fluid gets time to move
    std::discrete_distribution<int> kind({3, 3, 3, 3, 3, 3, 3, 3, 3, 1, 1, 3, 3, 3, 3, 3});
    switch (kind(rng_)) {
        case 0: a = act(K::H, slider(1.0, 2.5, false)); break;
        case 1: a = act(K::B, slider(1.0, 1e7, true)); break;
        case 2: a = paramAction(slider); break;
        case 3: a = act(K::Dt, slider(1e-5, 5e-3, true)); break;
        case 4: a = act(K::Kernel, 0.0, pick(3)); break;
        case 5: a = act(K::Method, 0.0, pick(3)); break;
        case 6: a = act(K::Walls, 0.0, pick(2)); break;
        case 7: a = act(K::Effect, 0.0, pick(static_cast<int>(listableEffects().size()))); break;
        case 8: a = act(K::Reset); break;
        case 9: a = act(K::Spacing, std::vector<double>{0.8, 1.0, 1.25}[static_cast<std::size_t>(pick(3))]); break;
        case 10: a = act(K::Scene, 0.0, 0, scenes_[static_cast<std::size_t>(pick(static_cast<int>(scenes_.size())))]); break;
        case 11: a = act(K::Record); break;
        case 12: a = act(K::Screenshot); break;
        case 13: a = act(K::Pause); break;
        case 14: a = act(K::Push, uniform(0.05, 0.3)); break;
        default: a = act(K::Pin, 0.0, pick(100000)); break;
    }
    return {a};
}

SoakMemoryVerdict judgeSoakMemory(const std::vector<MemorySample>& visits) {
    SoakMemoryVerdict v;
    for (const MemorySample& m : visits) v.imgui = std::max(v.imgui, m.imgui);
    if (visits.size() >= 3) {
        const auto growth = [&](auto of) {
            double g = 0.0;
            for (std::size_t k = 2; k < visits.size(); ++k) g = std::max(g, of(visits[k]) / of(visits[1]) - 1.0);
            return g;
        };
        const auto own = [](const MemorySample& m) { return static_cast<double>(m.own); };
        v.ownLargestVisit = growth(own);
        v.heap = growth([](const MemorySample& m) { return static_cast<double>(m.heapInUse) - static_cast<double>(m.imgui); });
        v.heapWithImGui = growth([](const MemorySample& m) { return static_cast<double>(m.heapInUse); });
        // the own memory by its trend: at one state it moves by up to 3 MB from visit to visit and back
        const std::size_t first = 1, half = (visits.size() - first) / 2;
        const auto mean = [&](std::size_t from, std::size_t to) {
            double m = 0.0;
            for (std::size_t k = from; k < to; ++k) m += own(visits[k]);
            return m / static_cast<double>(to - from);
        };
        v.own = mean(first + half, visits.size()) / mean(first, first + half) - 1.0;
    }
    v.ok = v.own <= kSoakMaxGrowth && v.heap <= kSoakMaxGrowth && v.imgui <= kImGuiCeiling;
    return v;
}

}  // namespace sph::app
