#include "sim/kernels.hpp"

namespace sph {

std::string_view kernelName(KernelKind kind) {
    switch (kind) {
        case KernelKind::CubicSpline: return "cubic_spline";
        case KernelKind::Muller: return "muller";
        case KernelKind::Gaussian: return "gaussian";
    }
    return "?";
}

float kernelSupport(KernelKind kind, float h) {
    switch (kind) {
        case KernelKind::CubicSpline: return CubicSpline{h}.support();
        case KernelKind::Muller: return Poly6{h}.support();
        case KernelKind::Gaussian: return Gaussian{h}.support();
    }
    return 0.0f;
}

}  // namespace sph
