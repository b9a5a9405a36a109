# The browser build (scripts/web runs it with Debian's emscripten into build-web/): the same sources
# as the desktop, for WebGL2. What a browser has no use for is left out here, by the build: OpenMP,
# EGL, the ffmpeg pipe, the batch commands, file output other than downloads.
#
# SPHDEMO_WEB_DEPS (set by scripts/web) holds what emscripten cannot take from /usr/include directly
# (that folder is the host's, with the host's C library): include/ with links to the header-only
# Debian packages (glm, toml++, CLI11, stb), and imgui-1.86/, Dear ImGui's sources from
# `apt-get source imgui` (Debian ships them only as the host's libimgui.a).
# SPHDEMO_WEB_THREADS: ON for the pthreads page (needs cross-origin isolation), OFF for the
# single-thread page that any static host can serve.
if(NOT SPHDEMO_WEB_DEPS)
  message(FATAL_ERROR "the web build needs -DSPHDEMO_WEB_DEPS=<folder> (scripts/web sets it up)")
endif()
option(SPHDEMO_WEB_THREADS "The pthreads page (a solver thread beside the page's)" ON)
set(IMGUI_DIR "${SPHDEMO_WEB_DEPS}/imgui-1.86")

# -fexceptions: scene errors are exceptions the page catches (emscripten leaves catching out by default)
add_compile_options(-Wall -Wextra -Wno-unknown-pragmas -msimd128 -fno-math-errno -fexceptions)
add_link_options(-fexceptions)
if(SPHDEMO_WEB_THREADS)
  add_compile_options(-pthread)
  add_link_options(-pthread)
endif()

# Stand-ins for the desktop's package targets, so src/*/CMakeLists.txt serve both builds.
add_library(web_headers INTERFACE)
target_include_directories(web_headers SYSTEM INTERFACE "${SPHDEMO_WEB_DEPS}/include")
target_compile_definitions(web_headers INTERFACE TOML_HEADER_ONLY=1 TOML_EXCEPTIONS=1)
add_library(glm::glm ALIAS web_headers)
add_library(tomlplusplus::tomlplusplus ALIAS web_headers)
add_library(CLI11::CLI11 ALIAS web_headers)
# No OpenMP: the solver's loops (sim/parallel/parallel_for.hpp) run on a pool of std::threads in the
# threaded page and serially in the single-thread one.
add_library(OpenMP::OpenMP_CXX INTERFACE IMPORTED)
# GL: OpenGL ES 3.0 (WebGL2) under the desktop loader's names (src/render/gles/glad/gl.h)
add_library(glad INTERFACE)
target_include_directories(glad BEFORE INTERFACE "${CMAKE_SOURCE_DIR}/src/render/gles")
set(SPHDEMO_SHADER_HEADER "#version 300 es|precision highp float;|precision highp int;|precision highp sampler2D;")  # "|": a line break

add_library(imgui_web STATIC
  "${IMGUI_DIR}/imgui.cpp" "${IMGUI_DIR}/imgui_draw.cpp" "${IMGUI_DIR}/imgui_tables.cpp" "${IMGUI_DIR}/imgui_widgets.cpp"
  "${IMGUI_DIR}/backends/imgui_impl_glfw.cpp" "${IMGUI_DIR}/backends/imgui_impl_opengl3.cpp")
target_include_directories(imgui_web SYSTEM PUBLIC "${IMGUI_DIR}" PRIVATE "${IMGUI_DIR}/backends")
target_compile_options(imgui_web PRIVATE -w -sUSE_GLFW=3)

add_subdirectory(src/sim)
if(SPHDEMO_WEB_THREADS)
  target_sources(sphsim PRIVATE src/sim/parallel/parallel_pool.cpp)
  target_compile_definitions(sphsim PUBLIC SPHDEMO_WORKER_POOL)
endif()
add_subdirectory(src/surface)
add_subdirectory(src/render)
add_subdirectory(src/app/web)
