find_package(benchmark REQUIRED)
add_executable(sphbench sphbench.cpp)
target_link_libraries(sphbench PRIVATE sphsim sphsurface benchmark::benchmark)
target_compile_definitions(sphbench PRIVATE SPHDEMO_ASSET_DIR="${SPHDEMO_ASSET_DIR}")
set_target_properties(sphbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# Smoke run in ctest (that it builds and runs); the figures come from a full run (README).
add_test(NAME sphbench_smoke COMMAND sphbench --benchmark_filter=BruteForce --benchmark_min_time=0.01)

# The drawing side: particle upload (float vs half), drawing, readback and PNG encoding per frame.
add_executable(renderbench render_bench.cpp)
target_link_libraries(renderbench PRIVATE sphapp benchmark::benchmark)
set_target_properties(renderbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_test(NAME renderbench_smoke COMMAND renderbench --benchmark_filter=Upload --benchmark_min_time=0.01)
set_tests_properties(renderbench_smoke PROPERTIES SKIP_RETURN_CODE 77)
