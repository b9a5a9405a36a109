#pragma once
// Capillary checks with known answers (../shared/reference/effects.md): a free drop's mode-2
// oscillation (Rayleigh 1879, omega^2 = 8 sigma / (rho R^3); damped at Lamb's 5 nu / R^2) and the
// decay of a shear wave (u_x = U cos(k z) decays as exp(-nu k^2 t)). The surface-tension and viscosity
// tests and the accuracy study's effect sweeps run them.

#include <cstddef>
#include <string>

#include <glm/vec3.hpp>

namespace sph {

struct Scene;

/// A scene text: zero gravity, clamp walls far off (the 1 m box), one block of fluid of half-extents
/// `half` centred at (0, 0, 0.5), h = 1.2 spacings, B = 5000 Pa, pressure + viscosity + surface_tension.
[[nodiscard]] std::string zeroGravityBlockScene(const std::string& method, float spacing, glm::vec3 half, float sigma, float mu);

struct RayleighCase {
    std::string method = "pbf";
    float sigma = 2.0f;     ///< N/m
    float mu = 0.05f;       ///< Pa s
    float radius = 0.1f;    ///< m
    float spacing = 0.01f;  ///< m
    double seconds = 3.0;
};

struct RayleighRun {
    double omega = 0.0;        ///< rad/s, from the zero crossings of the deformation
    double theoryOmega = 0.0;  ///< Rayleigh's sqrt(8 sigma / (rho0 R^3))
    double decayRate = 0.0;    ///< 1/s, from the first and last peaks' amplitudes
    double lambRate = 0.0;     ///< 5 nu / R^2
    int crossings = 0;
    long long steps = 0;
    std::size_t particles = 0;
    std::string failure;       ///< the blow-up guard's message if the run failed, else ""
};

/// A sphere of radius R stretched 8 % along x (volume kept), released at rest at zero gravity; the
/// deformation (<x^2> - <y^2 + z^2>/2) / (<x^2> + <y^2 + z^2>/2) is sampled at 240 Hz.
[[nodiscard]] RayleighRun rayleighDrop(const RayleighCase& c);

/// The wobble of a scene's free drop: the same deformation as rayleighDrop's, sampled at 240 Hz from
/// `from` to `seconds` (the scene as it is: its blobs, sigma, solver), its crossings giving omega.
[[nodiscard]] RayleighRun sceneWobble(const Scene& scene, double from, double seconds);

struct YoungLaplaceCase {
    float sigma = 5.0f;     ///< N/m
    float mu = 5.0f;        ///< Pa s: damps the start's wobble; a drop at rest feels none of it
    float radius = 0.15f;   ///< m
    float spacing = 0.01f;  ///< m
    double seconds = 3.5;
    double averageFrom = 2.5;  ///< s: the drop has settled by then (its interior pressure stops rising)
};

struct YoungLaplaceRun {
    double solverPressure = 0.0;  ///< Pa: the pressure solver's p, mean over the interior and the samples
    double pressureStress = 0.0;  ///< Pa: the pressure force's virial over the same particles (~ p)
    double cohesionStress = 0.0;  ///< Pa: the cohesion's virial over them (< 0: a tension)
    double jump = 0.0;            ///< Pa: the two virials' sum, the interior's mechanical pressure (outside: 0)
    double laplace = 0.0;         ///< Pa: 2 sigma / R
    std::size_t particles = 0, interior = 0;  ///< the drop's, and the mean count sampled inside
    int samples = 0;
    std::string failure;
};

/// A sphere of radius R released at rest at zero gravity (DFSPH at 0.01 %), its interior (the particles
/// more than 1.5 supports inside R, about the centre of mass) sampled at 10 Hz from `averageFrom`.
/// The interior's mechanical pressure is the virial 1/(6 V_i) sum_j x_ij . F_ij of the pair forces
/// (Irving & Kirkwood), F_ij j's force on i: the pressure force's, which is p up to the kernel sum's
/// consistency (0.99 p in a relaxed drop), and the cohesion's, a tension: the pair attraction that holds
/// the drop pulls on the interior as a stress of its own (-87 Pa per N/m of sigma at h = 1.2 spacings),
/// which the solver's p balances on top of the Laplace jump.
[[nodiscard]] YoungLaplaceRun youngLaplaceDrop(const YoungLaplaceCase& c);

struct ShearWaveRun {
    double rate = 0.0;      ///< measured decay rate of the wave's amplitude, 1/s
    double analytic = 0.0;  ///< nu k^2
    double seconds = 0.0;   ///< simulated
    long long steps = 0;
    std::size_t particles = 0;
    std::string failure;
};

/// The shear wave's scene text: a 0.3 x 0.1 x 0.2 m block at zero gravity at 1 cm (WCSPH, B = 2000 Pa,
/// h = 1.2 spacings, mu = 10 Pa s, clamp walls), pressure + viscosity; tables may be appended to it.
[[nodiscard]] std::string shearBlockScene();

/// A 0.3 x 0.1 x 0.2 m block at zero gravity (6,000 particles at 1 cm, WCSPH, B = 2000 Pa) starts with
/// u_x = 0.05 cos(2 pi (z - z0) / 0.2) m/s and runs for `seconds` in frames of 1/120 s with the viscosity
/// `method` ("explicit" or "implicit") at mu (Pa s).
[[nodiscard]] ShearWaveRun shearWave(const std::string& method, float mu, double seconds);

}  // namespace sph
