# The app room: command line, frame loop, window and EGL contexts, panel, recording. Wiring only.
add_library(sphapp STATIC
  assets.cpp
  cli.cpp
  compare.cpp
  egl_context.cpp
  frame_recorder.cpp
  frame_snapshot.cpp
  headless.cpp
  inspector.cpp
  panel.cpp
  script.cpp
  scene_drawing.cpp
  sim_runner.cpp
  soak.cpp
  study.cpp
  window.cpp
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
