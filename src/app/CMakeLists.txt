# The app room: command line, frame loop, window and EGL contexts, panel, recording. Wiring only.
# Its folders (docs/architecture.md):
#   cli/      the command line: one CLI11 parser, the run and its subcommands compare and study
#   runtime/  what every front end runs on: the solver thread, snapshots, drawing a snapshot, scripts, EGL
#   ui/       the Dear ImGui panel (one function per section), its rules, the teaching views
#   window/   the GLFW window: its frame loop, input, the soak test's driver
#   batch/    runs without a window: headless, compare, bench, the accuracy and validation studies
#   record/   files a run writes: PNG and video frames, stats.csv, inspect.csv
include(window_sources.cmake)
add_library(sphapp STATIC
  ${SPHDEMO_WINDOW_SOURCES}
  runtime/allocator.cpp
  runtime/offscreen.cpp
  runtime/egl_context.cpp
  runtime/sim_runner_thread.cpp
  window/platform_desktop.cpp
  window/soak_memory.cpp
  batch/headless.cpp
  batch/compare.cpp
  batch/bench.cpp
  batch/study.cpp
  batch/study_runs.cpp
  batch/study_report.cpp
  batch/study_effects.cpp
  batch/validation.cpp
  batch/validation_report.cpp
)
target_include_directories(sphapp PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(sphapp PUBLIC sphsim sphsurface sphrender CLI11::CLI11 glfw PkgConfig::EGL PkgConfig::IMGUI PkgConfig::STB
                      Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(sphapp PRIVATE
  SPHDEMO_ASSET_DIR="${SPHDEMO_ASSET_DIR}"
  SPHDEMO_VERSION="${PROJECT_VERSION}")

add_executable(sphdemo main.cpp)
target_link_libraries(sphdemo PRIVATE sphapp)
set_target_properties(sphdemo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
