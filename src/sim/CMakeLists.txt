# The simulation room: pure C++, no OpenGL, no windowing. Its folders (docs/architecture.md):
#   (top)       the solver, its step controller, parameters, kernels, the particle state and measurements
#   effects/    the effect registry and one file per force effect
#   pressure/   the pressure-solver seam and its three solvers
#   stages/     the stages every step runs (density, integration, the solids' coupling) and their context
#   boundary/   the domain's walls: wall samples, their forces, the clamp
#   neighbors/  the cell grid and the neighbour lists
#   scene/      scene files: reading, overrides, elements, building, set-up, describe
#   play/       obstacles and bodies, sources, the player's input
#   io/         files: atomic writes, PLY export
#   validation/ published reference data and the checks with known answers (capillary.hpp, checks.hpp)
#               that the studies (and docs/validation.md) and the tests run
add_library(sphsim STATIC
  kernels.cpp
  solver.cpp
  solver_play.cpp
  solver_inspect.cpp
  solver_params.cpp
  step_control.cpp
  frame_stats.cpp
  step_limits.cpp
  effects/registry.cpp
  effects/gravity.cpp
  effects/foam.cpp
  effects/viscosity.cpp
  effects/external.cpp
  effects/surface_tension.cpp
  effects/vorticity.cpp
  pressure/pressure_solver.cpp
  pressure/wcsph.cpp
  pressure/dfsph.cpp
  pressure/pbf.cpp
  stages/density.cpp
  stages/integrate.cpp
  stages/solid_coupling.cpp
  boundary/wall_samples.cpp
  boundary/wall_forces.cpp
  neighbors/spatial_hash.cpp
  neighbors/neighbor_lists.cpp
  neighbors/neighborhood.cpp
  scene/reader.cpp
  scene/overrides.cpp
  scene/build.cpp
  scene/effect_params.cpp
  scene/elements.cpp
  scene/setup.cpp
  scene/describe.cpp
  play/shapes.cpp
  play/rigid_bodies.cpp
  play/sources.cpp
  play/interaction.cpp
  io/particle_ply.cpp
  io/atomic_file.cpp
  validation/dam_break_reference.cpp
  validation/capillary.cpp
  validation/checks.cpp
)
target_include_directories(sphsim PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(sphsim PUBLIC glm::glm OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus)
