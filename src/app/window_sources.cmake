# The window's sources, relative to src/app: what the desktop's sphapp and the browser's page
# (src/app/web) both build: the command line, the solver runner, the panel, the frame loop, input,
# the soak's driver and what a window records. Each build adds its own platform
# (window/platform_desktop.cpp or web/platform_web.cpp), solver-runner mode and memory sample.
set(SPHDEMO_WINDOW_SOURCES
  cli/command_line.cpp
  runtime/assets.cpp
  runtime/keys.cpp
  runtime/frame_snapshot.cpp
  runtime/scene_drawing.cpp
  runtime/script.cpp
  runtime/sim_runner.cpp
  ui/panel.cpp
  ui/panel_rules.cpp
  ui/panel_plots.cpp
  ui/teach_panel.cpp
  ui/style.cpp
  ui/inspector.cpp
  ui/compare_labels.cpp
  window/window.cpp
  window/demo.cpp
  window/input.cpp
  window/soak.cpp
  window/soak_run.cpp
  record/frame_recorder.cpp
  record/stats_csv.cpp
  record/frame_rows.cpp
  record/inspect_csv.cpp
)
