# The simulation room: pure C++, no OpenGL, no windowing.
add_library(sphsim STATIC
  kernels.cpp
  neighbors/spatial_hash.cpp
  neighbors/neighbor_lists.cpp
  neighbors/neighborhood.cpp
  effects.cpp
  boundary_particles.cpp
  solver.cpp
  solver_params.cpp
  step_control.cpp
  stages/density.cpp
  stages/pressure_solver.cpp
  stages/pressure_wcsph.cpp
  stages/pressure_dfsph.cpp
  stages/pressure_pbf.cpp
  stages/viscosity.cpp
  stages/gravity.cpp
  stages/walls.cpp
  stages/integrate.cpp
  stages/external.cpp
  stages/solid_coupling.cpp
  solids.cpp
  sources.cpp
  interaction.cpp
  scene.cpp
  frame_stats.cpp
  particle_ply.cpp
  atomic_file.cpp
  dam_break_reference.cpp
)
target_include_directories(sphsim PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(sphsim PUBLIC glm::glm OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus)
