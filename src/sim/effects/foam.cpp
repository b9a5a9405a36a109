// Spray, foam and bubbles (Ihmsen et al. 2012): see foam.hpp.
#include "sim/effects/foam.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "sim/neighbors/neighborhood.hpp"
#include "sim/neighbors/spatial_hash.hpp"
#include "sim/stages/context.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph {

namespace {

/// Phi: I clamped to [lo, hi], scaled to [0, 1].
float potential(float v, float lo, float hi) {
    if (hi <= lo) return v >= hi ? 1.0f : 0.0f;
    return (std::clamp(v, lo, hi) - lo) / (hi - lo);
}

/// A uniform number in [0, 1) from (id, step, k): splitmix64 of their mix.
float uniform01(std::uint32_t id, std::uint64_t step, std::uint32_t k) {
    std::uint64_t z = (static_cast<std::uint64_t>(id) << 32 ^ step * 0x9E3779B97F4A7C15ull) + k * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<float>(z >> 40) * (1.0f / 16777216.0f);
}

/// Calls f(j, d = p - x_j, r) for the fluid particles within H of p (j == skip left out).
template <class F>
void forNeighbours(const FluidView& v, glm::vec3 p, std::size_t skip, F&& f) {
    const SpatialHash& g = *v.grid;
    std::uint32_t b[9], e[9];
    const int ranges = g.candidateRanges(p, v.support, b, e);
    const float* x = g.sortedX().data();
    const float* y = g.sortedY().data();
    const float* z = g.sortedZ().data();
    const float h2 = v.support * v.support;
    for (int k = 0; k < ranges; ++k)
        for (std::uint32_t j = b[k]; j < e[k]; ++j) {
            if (j == skip) continue;
            const glm::vec3 d(p.x - x[j], p.y - y[j], p.z - z[j]);
            const float r2 = glm::dot(d, d);
            if (r2 >= h2 || r2 < 1e-18f) continue;
            f(j, d, std::sqrt(r2));
        }
}

/// The same for fluid particle i's own neighbours: its lists where the solver has them.
template <class F>
void forFluidNeighbours(const FluidView& v, std::size_t i, F&& f) {
    const SpatialHash& g = *v.grid;
    const float* x = g.sortedX().data();
    const float* y = g.sortedY().data();
    const float* z = g.sortedZ().data();
    const glm::vec3 p(x[i], y[i], z[i]);
    if (!v.neighbours) {
        forNeighbours(v, p, i, f);
        return;
    }
    const float h2 = v.support * v.support;
    v.neighbours->visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
        for (std::uint32_t k = b; k < e; ++k) {
            const auto j = static_cast<std::uint32_t>(spanIndex<decltype(exact)>(idx, k));
            if (j == i) continue;
            const glm::vec3 d(p.x - x[j], p.y - y[j], p.z - z[j]);
            const float r2 = glm::dot(d, d);
            if (r2 >= h2 || r2 < 1e-18f) continue;
            f(j, d, std::sqrt(r2));
        }
    });
}

}  // namespace

FoamParams foamParams(const SolverParams& p) {
    const auto value = [&](std::string_view key) { return effectParamValue(p, Effect::Foam, key); };
    FoamParams f;
    f.maxCount = static_cast<std::size_t>(std::max(0.0f, value("max_count")));
    f.trappedAir = value("trapped_air");
    f.waveCrest = value("wave_crest");
    f.lifetime = value("lifetime");
    f.trappedMin = value("trapped_air_min");
    f.trappedMax = value("trapped_air_max");
    f.crestMin = value("wave_crest_min");
    f.crestMax = value("wave_crest_max");
    f.kineticMin = value("kinetic_min");
    f.kineticMax = value("kinetic_max");
    return f;
}

void FoamSystem::clear() {
    x_.clear();
    v_.clear();
    life_.clear();
    kind_.clear();
}

void FoamSystem::add(glm::vec3 x, glm::vec3 v, float life) {
    x_.push_back(x);
    v_.push_back(v);
    life_.push_back(life);
    kind_.push_back(DiffuseKind::Spray);
}

std::size_t FoamSystem::count(DiffuseKind k) const { return static_cast<std::size_t>(std::count(kind_.begin(), kind_.end(), k)); }

void FoamSystem::step(const FluidView& f, const FoamParams& p, float dt) {
    ++step_;
    if (f.grid && f.count > 0) emit(f, p, dt);
    advect(f, p, dt);
}

void FoamSystem::emit(const FluidView& f, const FoamParams& p, float dt) {
    const std::size_t n = f.count;
    // nothing emits below the kinetic potential's lower clamp: a calm tank costs one pass over the speeds
    const float v2min = 2.0f * p.kineticMin;
    const bool any = par::reduce(
        n, par::Split::Even, 0, false,
        [=, &f](std::size_t i, bool& acc) { acc = acc || glm::dot(f.velocity[i], f.velocity[i]) > v2min; }, std::logical_or<>());
    if (!any) return;
    normal_.resize(n);
    rate_.assign(n, 0.0f);
    const float* sx = f.grid->sortedX().data();
    const float* sy = f.grid->sortedY().data();
    const float* sz = f.grid->sortedZ().data();
    const float H = f.support;
    const auto weight = [H](float r) { return 1.0f - r / H; };
    // the surface normals: the weighted directions away from the neighbours
    par::forEach(n, par::Split::Even, 0, [=, this](std::size_t i) {
        glm::vec3 s(0.0f);
        forFluidNeighbours(f, i, [&](std::uint32_t, glm::vec3 d, float r) { s += d * (weight(r) / r); });
        const float l = glm::length(s);
        normal_[i] = l > 1e-6f ? s / l : glm::vec3(0.0f);
    });
    // the potentials and each particle's expected emissions
    par::forEach(n, par::Split::Even, 0, [=, this](std::size_t i) {
        const glm::vec3 vi = f.velocity[i];
        const float energy = 0.5f * glm::dot(vi, vi);
        const float ik = potential(energy, p.kineticMin, p.kineticMax);
        if (ik <= 0.0f) return;
        const glm::vec3 ni = normal_[i];
        float vdiff = 0.0f, kappa = 0.0f;
        forFluidNeighbours(f, i, [&](std::uint32_t j, glm::vec3 d, float r) {
            const float w = weight(r);
            const glm::vec3 vij = vi - f.velocity[j];
            const float s = glm::length(vij);
            if (s > 1e-6f) vdiff += s * (1.0f - glm::dot(vij / s, d / r)) * w;
            if (glm::dot(-d / r, ni) < 0.0f) kappa += (1.0f - glm::dot(ni, normal_[j])) * w;  // x^_ji . n^_i < 0
        });
        const float speed = std::sqrt(2.0f * energy);
        const bool crest = glm::dot(ni, ni) > 0.0f && speed > 0.0f && glm::dot(vi / speed, ni) >= 0.6f;
        const float ita = potential(vdiff, p.trappedMin, p.trappedMax);
        const float iwc = crest ? potential(kappa, p.crestMin, p.crestMax) : 0.0f;
        rate_[i] = ik * (p.trappedAir * ita + p.waveCrest * iwc) * dt;
    });
    // emission in the sorted order, so the budget cuts the same particles for any thread count
    const float rv = 0.5f * f.spacing;
    for (std::size_t i = 0; i < n && x_.size() < p.maxCount; ++i) {
        if (rate_[i] <= 0.0f) continue;
        const std::uint32_t id = f.id[i];
        const int count = static_cast<int>(std::floor(rate_[i] + uniform01(id, step_, 0)));
        const glm::vec3 vi = f.velocity[i];
        const float speed = glm::length(vi);
        const glm::vec3 axis = speed > 1e-6f ? vi / speed : glm::vec3(0.0f, 0.0f, 1.0f);
        const glm::vec3 helper = std::abs(axis.z) < 0.9f ? glm::vec3(0.0f, 0.0f, 1.0f) : glm::vec3(1.0f, 0.0f, 0.0f);
        const glm::vec3 e1 = glm::normalize(glm::cross(axis, helper)), e2 = glm::cross(axis, e1);
        for (int k = 0; k < count && x_.size() < p.maxCount; ++k) {
            const float r = rv * std::sqrt(uniform01(id, step_, 1 + 3 * k));
            const float theta = 6.2831853f * uniform01(id, step_, 2 + 3 * k);
            const float along = uniform01(id, step_, 3 + 3 * k) * speed * dt;
            const glm::vec3 at = glm::vec3(sx[i], sy[i], sz[i]) + r * std::cos(theta) * e1 + r * std::sin(theta) * e2 + along * axis;
            x_.push_back(glm::clamp(at, f.domainMin, f.domainMax));
            v_.push_back(vi);
            life_.push_back(p.lifetime);
            kind_.push_back(DiffuseKind::Spray);
            ++emitted_;
        }
    }
}

void FoamSystem::advect(const FluidView& f, const FoamParams& p, float dt) {
    const std::size_t m = x_.size();
    const bool fluid = f.grid && f.count > 0;
    par::forEach(m, par::Split::Even, 0, [=, this](std::size_t d) {
        int nb = 0;
        glm::vec3 vsum(0.0f);
        float wsum = 0.0f;
        if (fluid)
            forNeighbours(f, x_[d], static_cast<std::size_t>(-1), [&](std::uint32_t j, glm::vec3, float r) {
                const float w = 1.0f - r / f.support;
                vsum += w * f.velocity[j];
                wsum += w;
                ++nb;
            });
        const glm::vec3 vf = wsum > 0.0f ? vsum / wsum : v_[d];
        glm::vec3& v = v_[d];
        if (nb < 6) {
            kind_[d] = DiffuseKind::Spray;
            v += dt * f.gravity;
        } else if (nb <= 20) {
            kind_[d] = DiffuseKind::Foam;
            v = vf;
            life_[d] -= dt;
        } else {
            kind_[d] = DiffuseKind::Bubble;
            v += dt * (-p.buoyancy * f.gravity) + p.drag * (vf - v);
        }
        glm::vec3 x = x_[d] + dt * v;
        for (int a = 0; a < 3; ++a) {
            if (x[a] < f.domainMin[a]) {
                x[a] = f.domainMin[a];
                v[a] = std::max(v[a], 0.0f);
            } else if (x[a] > f.domainMax[a]) {
                x[a] = f.domainMax[a];
                v[a] = std::min(v[a], 0.0f);
            }
        }
        x_[d] = x;
    });
    // the dead go, keeping the order of the living
    std::size_t k = 0;
    for (std::size_t d = 0; d < m; ++d) {
        if (life_[d] <= 0.0f) continue;
        x_[k] = x_[d];
        v_[k] = v_[d];
        life_[k] = life_[d];
        kind_[k] = kind_[d];
        ++k;
    }
    x_.resize(k);
    v_.resize(k);
    life_.resize(k);
    kind_.resize(k);
}

void FoamEffect::afterStep(const stages::Context& c, float dt) {
    FluidView v;
    v.grid = &c.grid;
    v.neighbours = &c.fluid;
    v.velocity = c.state.velocity.data();
    v.id = c.state.id.data();
    v.count = c.size();
    v.support = std::min(c.support, c.grid.cellSize());
    v.spacing = c.params.spacing;
    v.gravity = c.params.gravity;
    v.domainMin = c.domain.min;
    v.domainMax = c.domain.max;
    system_.step(v, foamParams(c.params), dt);
}

namespace effects {

namespace {

ParamSpec foamParam(std::string_view key, std::string_view unit, std::string_view help, double lo, double hi, double def,
                    PanelSlider panel, ParamKind kind = ParamKind::Number) {
    return tableParam("foam", key, unit, help, lo, hi, def, panel, kind);
}

}  // namespace

EffectInfo foamEffect() {
    EffectInfo e;
    e.name = "foam";
    e.summary = "spray, foam and bubbles: one-way diffuse particles from trapped air, wave crests and kinetic energy (Ihmsen et al. 2012)";
    e.kind = EffectKind::Observer;
    e.needs = {.neighbors = true};
    const PanelSlider hidden{.shown = false};
    e.params = {
        foamParam("max_count", "", "the budget: diffuse particles at most", 0, 2e6, 10000,
                  {.shown = true, .min = 0.0f, .max = 200000.0f, .logarithmic = false, .format = "%.0f particles"}, ParamKind::Integer),
        foamParam("trapped_air", "1/s", "k_ta: diffuse particles a second from fluid meeting fluid (impacts)", 0, 1e6, 200,
                  {.shown = true, .min = 0.0f, .max = 5000.0f, .logarithmic = false, .format = "%.0f /s"}),
        foamParam("wave_crest", "1/s", "k_wc: diffuse particles a second from breaking wave crests", 0, 1e6, 200,
                  {.shown = true, .min = 0.0f, .max = 5000.0f, .logarithmic = false, .format = "%.0f /s"}),
        foamParam("lifetime", "s", "how long a foam particle lives on the surface", 0.05, 60, 3,
                  {.shown = true, .min = 0.1f, .max = 20.0f, .logarithmic = true, .format = "%.2f s"}),
        foamParam("trapped_air_min", "m/s", "the trapped-air potential's lower clamp (v_diff)", 0, 100, 1, hidden),
        foamParam("trapped_air_max", "m/s", "the trapped-air potential's upper clamp (v_diff)", 0, 100, 6, hidden),
        foamParam("wave_crest_min", "", "the wave-crest potential's lower clamp (curvature)", 0, 100, 0.3, hidden),
        foamParam("wave_crest_max", "", "the wave-crest potential's upper clamp (curvature)", 0, 100, 2, hidden),
        foamParam("kinetic_min", "J/kg", "the kinetic potential's lower clamp (|v|^2 / 2)", 0, 1000, 1, hidden),
        foamParam("kinetic_max", "J/kg", "the kinetic potential's upper clamp (|v|^2 / 2)", 0, 1000, 8, hidden),
    };
    e.describe = [](const SolverParams& p) {
        const FoamParams f = foamParams(p);
        char b[192];
        std::snprintf(b, sizeof b, "at most %zu diffuse particles, k_ta %g /s, k_wc %g /s, foam lives %g s", f.maxCount,
                      static_cast<double>(f.trappedAir), static_cast<double>(f.waveCrest), static_cast<double>(f.lifetime));
        return std::string(b);
    };
    e.colour = {0.95f, 0.95f, 0.95f};
    e.observe = [] { return std::make_unique<FoamEffect>(); };
    return e;
}

}  // namespace effects

}  // namespace sph
