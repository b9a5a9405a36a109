# src/surface: colour field sampling and marching cubes (no GL). Depends on src/sim for the kernels.
add_library(sphsurface STATIC color_field.cpp marching_cubes.cpp mesh.cpp scalar_grid.cpp)
target_include_directories(sphsurface PUBLIC "${CMAKE_SOURCE_DIR}/src")
target_link_libraries(sphsurface PUBLIC sphsim glm::glm OpenMP::OpenMP_CXX)
