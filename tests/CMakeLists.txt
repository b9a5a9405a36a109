find_package(GTest REQUIRED)
include(GoogleTest)

# The tests mirror src/: tests/sim/<folder>/<file>_test.cpp tests src/sim/<folder>/<file>.cpp, one suite
# per file named as the file (CamelCase); tests/support/ holds what they share (scene paths, image
# support, running the binary). Each binary's properties are set once, here.

# A GoogleTest binary from SOURCES linked with LIBS; its tests are discovered, each with a 600 s limit
# and OpenMP's threads waiting passively (two tests share the two cores: scripts/test runs ctest -j2).
function(sphdemo_tests name)
  cmake_parse_arguments(T "OWN_MAIN" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(T_OWN_MAIN)
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock)
  else()
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  endif()
  target_compile_definitions(${name} PRIVATE
    SPHDEMO_ASSET_DIR="${SPHDEMO_ASSET_DIR}"
    SPHDEMO_REFERENCE_DIR="${CMAKE_SOURCE_DIR}/assets/reference"
    SPHDEMO_GOLDEN_DIR="${CMAKE_SOURCE_DIR}/tests/golden"
    SPHDEMO_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus"
    SPHDEMO_BIN="$<TARGET_FILE:sphdemo>")
  add_dependencies(${name} sphdemo)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")
endfunction()

# The simulation room: physics against analytic and published values, and its pieces' unit tests.
sphdemo_tests(sim_tests LIBS sphsim SOURCES
  sim/kernels_test.cpp
  sim/conservation_test.cpp
  sim/live_parameters_test.cpp
  sim/free_fall_test.cpp
  sim/hydrostatic_test.cpp
  sim/dam_break_test.cpp
  sim/hard_cases_test.cpp
  sim/solver_inspect_test.cpp
  sim/effects/registry_test.cpp
  sim/effects/foam_test.cpp
  sim/effects/surface_tension_test.cpp
  sim/effects/vorticity_test.cpp
  sim/effects/viscosity_test.cpp
  sim/pressure/pressure_solvers_test.cpp
  sim/pressure/pbf_settling_test.cpp
  sim/neighbors/spatial_hash_test.cpp
  sim/neighbors/neighbor_lists_test.cpp
  sim/scene/scenes_test.cpp
  sim/scene/blocks_test.cpp
  sim/play/bodies_test.cpp
  sim/play/meshes_test.cpp
  sim/play/mouse_force_test.cpp
  sim/play/obstacles_test.cpp
  sim/play/play_scenes_test.cpp
  sim/play/pool_test.cpp
  sim/play/sources_test.cpp
  sim/play/tank_motion_test.cpp
  sim/io/atomic_file_test.cpp
  sim/io/particle_ply_test.cpp
)

# The effect seam: a drag effect that only this binary registers (in its own main) shows in every place
# the registry feeds. Its own process: the other binaries see only the built-in effects.
sphdemo_tests(effect_seam_tests OWN_MAIN LIBS sphapp SOURCES sim/effects/effect_seam_test.cpp)

# The surface room: marching cubes and the colour field.
sphdemo_tests(surface_tests LIBS sphsurface SOURCES surface/marching_cubes_test.cpp surface/color_field_test.cpp)

# The render room in-process (EGL), and golden frames and frame properties through the binary.
sphdemo_tests(render_tests LIBS sphapp SOURCES
  render/colormap_test.cpp
  render/half_float_test.cpp
  render/camera_test.cpp
  render/renderer_gl_test.cpp
  render/renderer_water_test.cpp
  render/golden_test.cpp
  render/golden_compare_test.cpp
  render/frame_properties_test.cpp
  support/image_support.cpp
)

# The command line as users and scripts see it: the real binary, its exit codes, messages and files.
sphdemo_tests(app_tests SOURCES
  app/cli/cli_test.cpp
  app/cli/play_cli_test.cpp
  app/cli/teach_cli_test.cpp
  app/cli/faults_test.cpp
)

# The app room's pieces in-process: the solver thread, the script's input, the panel's rules, the
# teaching views, compare's labels, the soak's plan and memory sample.
sphdemo_tests(app_unit_tests LIBS sphapp SOURCES
  app/runtime/sim_runner_test.cpp
  app/runtime/play_input_test.cpp
  app/runtime/allocator_test.cpp
  app/ui/panel_rules_test.cpp
  app/ui/inspector_test.cpp
  app/batch/compare_test.cpp
  app/batch/bench_test.cpp
  app/window/soak_plan_test.cpp
  app/window/soak_memory_test.cpp
  app/record/frame_rows_test.cpp
)

# The window under Xvfb.
sphdemo_tests(window_tests LIBS glm::glm PkgConfig::STB SOURCES app/window/window_test.cpp support/image_support.cpp)

# The fuzzer's corpus, replayed by the ordinary suite (the fuzzer itself: scripts/fuzz, with clang).
sphdemo_tests(fuzz_replay_tests LIBS sphsim SOURCES fuzz/replay_test.cpp fuzz/scene_input.cpp)

# The accuracy study's directions: one process for all its cases, so the (11 s) tiny study runs once
# instead of once per discovered test.
add_executable(study_tests app/batch/study_test.cpp)
target_include_directories(study_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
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

# The validation page against a fresh quick run of its checks (about 2.5 minutes on 2 cores): one
# process, the page's checks once.
sphdemo_tests(validation_tests SOURCES app/batch/validation_test.cpp)
target_compile_definitions(validation_tests PRIVATE SPHDEMO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The browser page (build-web/, scripts/web) in Debian's headless chromium: tests/web/page_test.py.
# Skipped, saying so, where the page is not built (scripts/test always builds it); a failure where
# SPHDEMO_REQUIRE_GL is set (CI), as the GL tests.
add_test(NAME Web.PageRunsTheDefaultSceneInHeadlessChromium
         COMMAND /bin/sh -c "if [ ! -f '${CMAKE_SOURCE_DIR}/build-web/sphdemo-st.js' ] || [ ! -f '${CMAKE_SOURCE_DIR}/build-web/sphdemo-mt.js' ]; then echo 'build-web/ holds no page: run scripts/web'; [ -n \"$SPHDEMO_REQUIRE_GL\" ] && exit 1; exit 77; fi; exec /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/web/page_test.py' '${CMAKE_SOURCE_DIR}/build-web' '$<TARGET_FILE:sphdemo>' '${CMAKE_CURRENT_BINARY_DIR}/web-test'")
set_tests_properties(Web.PageRunsTheDefaultSceneInHeadlessChromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

if(SPHDEMO_BUILD_BENCH)
  add_subdirectory(bench)
endif()
