// The equation of state and the time-step limits that follow from the parameters.
#include "sim/solver_params.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace sph {

void EffectValues::set(int slot, float v) {
    if (slot < 0) return;
    const auto k = static_cast<std::size_t>(slot);
    if (k >= values_.size()) {
        values_.resize(k + 1, 0.0f);
        set_.resize(k + 1, false);
    }
    values_[k] = v;
    set_[k] = true;
}

void EffectValues::reset(int slot) {
    if (slot >= 0 && static_cast<std::size_t>(slot) < set_.size()) set_[static_cast<std::size_t>(slot)] = false;
}

bool EffectValues::operator==(const EffectValues& o) const {
    const std::size_t n = std::max(set_.size(), o.set_.size());
    for (std::size_t k = 0; k < n; ++k) {
        const bool a = k < set_.size() && set_[k], b = k < o.set_.size() && o.set_[k];
        if (a != b || (a && values_[k] != o.values_[k])) return false;
    }
    return true;
}

std::string_view neighborChoiceName(NeighborChoice c) {
    switch (c) {
        case NeighborChoice::Auto: return "auto";
        case NeighborChoice::Lists: return "lists";
        case NeighborChoice::Ranges: return "ranges";
    }
    return "?";
}

std::string_view methodName(PressureMethod m) {
    switch (m) {
        case PressureMethod::Wcsph: return "wcsph";
        case PressureMethod::Dfsph: return "dfsph";
        case PressureMethod::Pbf: return "pbf";
    }
    return "?";
}

std::string_view eosName(Eos e) { return e == Eos::Tait ? "tait" : "ideal_gas"; }
std::string_view boundaryName(BoundaryMethod b) { return b == BoundaryMethod::Clamp ? "clamp" : "particles"; }

float soundSpeed(const SolverParams& p) {
    const float k = p.eos == Eos::Tait ? p.gamma : 1.0f;
    return std::sqrt(k * p.B / p.rho0);
}

float eosPressure(const SolverParams& p, float x) {
    return p.eos == Eos::Tait ? p.B * (std::pow(x, p.gamma) - 1.0f) : p.B * (x - 1.0f);
}

float eosDensityRatio(const SolverParams& p, float pressure) {
    return p.eos == Eos::Tait ? std::pow(pressure / p.B + 1.0f, 1.0f / p.gamma) : pressure / p.B + 1.0f;
}

float eosCapRatio(const SolverParams& p, float heightM) {
    const float hydro = 2.0f * p.rho0 * glm::length(p.gravity) * heightM;
    if (!(p.B > 0.0f) || eosPressure(p, kMaxEosCompression) >= hydro) return kMaxEosCompression;
    return eosDensityRatio(p, hydro);
}

double eosInternalEnergy(const SolverParams& p, double x, double cap) {
    const auto u = [&](double y) {  // int_1^y p(z) / z^2 dz / rho0 for the uncapped EOS, closed form
        if (p.eos == Eos::Tait) {
            const double g = p.gamma;
            const double powTerm = g == 1.0 ? std::log(y) : (std::pow(y, g - 1.0) - 1.0) / (g - 1.0);
            return p.B / p.rho0 * (powTerm + 1.0 / y - 1.0);
        }
        return p.B / p.rho0 * (std::log(y) + 1.0 / y - 1.0);
    };
    if (x < 1.0) return p.clampNegativePressure ? 0.0 : u(x);
    if (x <= cap) return u(x);
    return u(cap) + eosPressure(p, static_cast<float>(cap)) / p.rho0 * (1.0 / cap - 1.0 / x);
}

double eosCapEnergy(const SolverParams& p, float heightM) {
    const double cap = eosCapRatio(p, heightM);  // u(cap) plus the flat-pressure tail to x -> infinity
    return eosInternalEnergy(p, cap, cap) + eosPressure(p, static_cast<float>(cap)) / (p.rho0 * cap);
}

}  // namespace sph
