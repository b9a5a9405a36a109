# The simulation room: pure C++, no OpenGL, no windowing.
add_library(sphsim STATIC
  kernels.cpp
  spatial_hash.cpp
  effects.cpp
  boundary_particles.cpp
  solver.cpp
  scene.cpp
  frame_stats.cpp
  particle_ply.cpp
  atomic_file.cpp
  dam_break_reference.cpp
)
target_include_directories(sphsim PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(sphsim PUBLIC glm::glm OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus)
