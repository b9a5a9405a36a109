find_package(GTest REQUIRED)
include(GoogleTest)

# Physics and unit tests of the simulation room.
add_executable(sim_tests
  sim/kernels_test.cpp
  sim/neighbors/spatial_hash_test.cpp
  sim/neighbors/neighbor_lists_test.cpp
  sim/scene_test.cpp
  sim/conservation_test.cpp
  sim/free_fall_test.cpp
  sim/hydrostatic_test.cpp
  sim/dam_break_test.cpp
  sim/hard_cases_test.cpp
  sim/pressure_solvers_test.cpp
  sim/play_test.cpp
  sim/inspect_test.cpp
)
target_link_libraries(sim_tests PRIVATE sphsim GTest::gtest_main GTest::gmock)
target_compile_definitions(sim_tests PRIVATE
  SPHDEMO_ASSET_DIR="${SPHDEMO_ASSET_DIR}"
  SPHDEMO_REFERENCE_DIR="${CMAKE_SOURCE_DIR}/assets/reference")
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")

# Command-line tests: run the real sphdemo binary.
add_executable(app_tests app/cli_test.cpp)
target_link_libraries(app_tests PRIVATE GTest::gtest_main)
target_compile_definitions(app_tests PRIVATE SPHDEMO_BIN="$<TARGET_FILE:sphdemo>" SPHDEMO_ASSET_DIR="${SPHDEMO_ASSET_DIR}")
add_dependencies(app_tests sphdemo)
gtest_discover_tests(app_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")

# The surface room: marching cubes and the colour field.
add_executable(surface_tests surface/marching_cubes_test.cpp)
target_link_libraries(surface_tests PRIVATE sphsurface GTest::gtest_main)
gtest_discover_tests(surface_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")

# Render tests: the render room in-process (EGL), golden frames and frame properties through the binary.
add_executable(render_tests render/renderer_test.cpp render/golden_test.cpp render/image_support.cpp)
target_link_libraries(render_tests PRIVATE sphapp GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE SPHDEMO_BIN="$<TARGET_FILE:sphdemo>"
  SPHDEMO_ASSET_DIR="${SPHDEMO_ASSET_DIR}" SPHDEMO_GOLDEN_DIR="${CMAKE_SOURCE_DIR}/tests/golden")
add_dependencies(render_tests sphdemo)
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")

# The app room's pieces in-process (solver thread, panel rules).
add_executable(app_unit_tests app/sim_runner_test.cpp app/play_input_test.cpp app/inspector_test.cpp)
target_link_libraries(app_unit_tests PRIVATE sphapp GTest::gtest_main)
target_compile_definitions(app_unit_tests PRIVATE SPHDEMO_ASSET_DIR="${SPHDEMO_ASSET_DIR}")
gtest_discover_tests(app_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")

# The accuracy study's directions: one process for all its cases, so the (11 s) tiny study runs once
# instead of once per discovered test.
add_executable(study_tests app/study_test.cpp)
target_link_libraries(study_tests PRIVATE sphapp GTest::gmock GTest::gtest_main)
target_compile_definitions(study_tests PRIVATE SPHDEMO_ASSET_DIR="${SPHDEMO_ASSET_DIR}")
add_test(NAME Study.TinyStudyTradesGoTheExpectedWay COMMAND study_tests)
# It compares what settings cost in CPU time, on one thread: wall time counts what other programs take
# of the cores too, and two OpenMP threads of these small runs are mostly their barriers (under
# stress-ng --cpu 2 both flipped a comparison; one thread's CPU time held in every loaded run). It still
# runs alone (RUN_SERIAL): beside another test (ctest -j2) the Mueller and clamp runs once measured
# 6 % dearer than their references in wall time.
set_tests_properties(Study.TinyStudyTradesGoTheExpectedWay PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
                     ENVIRONMENT "OMP_WAIT_POLICY=passive;OMP_NUM_THREADS=1")

# The window under Xvfb.
add_executable(window_tests app/window_test.cpp render/image_support.cpp)
target_link_libraries(window_tests PRIVATE GTest::gmock GTest::gtest_main glm::glm PkgConfig::STB)
target_compile_definitions(window_tests PRIVATE SPHDEMO_BIN="$<TARGET_FILE:sphdemo>")
add_dependencies(window_tests sphdemo)
gtest_discover_tests(window_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")

if(SPHDEMO_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The fuzzer's corpus, replayed by the ordinary suite (the fuzzer itself: scripts/fuzz, with clang).
add_executable(fuzz_replay_tests fuzz/replay_test.cpp fuzz/scene_input.cpp)
target_link_libraries(fuzz_replay_tests PRIVATE sphsim GTest::gtest_main)
target_compile_definitions(fuzz_replay_tests PRIVATE SPHDEMO_ASSET_DIR="${SPHDEMO_ASSET_DIR}"
  SPHDEMO_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
gtest_discover_tests(fuzz_replay_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")
