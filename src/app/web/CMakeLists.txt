# The page's program (cmake/web.cmake): the window's frame loop, panel, input and solver thread of the
# desktop app, with the browser's platform (platform_web.cpp) and entry point (web_main.cpp). Left out
# by this list: EGL and offscreen rendering, the batch commands (headless, compare, study, bench).
set(APP "${CMAKE_SOURCE_DIR}/src/app")
if(SPHDEMO_WEB_THREADS)
  set(PAGE sphdemo-mt)
else()
  set(PAGE sphdemo-st)
endif()
include(../window_sources.cmake)
list(TRANSFORM SPHDEMO_WINDOW_SOURCES PREPEND "${APP}/")
add_executable(${PAGE}
  web_main.cpp
  platform_web.cpp
  soak_memory_web.cpp
  ${SPHDEMO_WINDOW_SOURCES}
)
target_include_directories(${PAGE} PRIVATE "${CMAKE_SOURCE_DIR}/src")
target_link_libraries(${PAGE} PRIVATE sphsim sphsurface sphrender imgui_web web_headers)
target_compile_options(${PAGE} PRIVATE -sUSE_GLFW=3)
target_compile_definitions(${PAGE} PRIVATE SPHDEMO_ASSET_DIR="/assets" SPHDEMO_VERSION="${PROJECT_VERSION}")
set(FONT /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf)
target_link_options(${PAGE} PRIVATE
  -sUSE_GLFW=3 -sMIN_WEBGL_VERSION=2 -sMAX_WEBGL_VERSION=2
  -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=268435456 -sMAXIMUM_MEMORY=2147483648
  -sEXIT_RUNTIME=0 -sEXPORTED_RUNTIME_METHODS=[ccall,FS]
  "--preload-file=${CMAKE_SOURCE_DIR}/assets/scenes@/assets/scenes"
  "--preload-file=${CMAKE_SOURCE_DIR}/assets/models@/assets/models"
  "--preload-file=${FONT}@${FONT}")
if(SPHDEMO_WEB_THREADS)
  target_sources(${PAGE} PRIVATE ${APP}/runtime/sim_runner_thread.cpp)
  target_link_options(${PAGE} PRIVATE "-sPTHREAD_POOL_SIZE=Math.min(navigator.hardwareConcurrency||2,8)+1")
else()
  target_sources(${PAGE} PRIVATE sim_runner_inline.cpp)
endif()
if(SPHDEMO_WEB_OUT)
  set_target_properties(${PAGE} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${SPHDEMO_WEB_OUT}")
endif()

# The step's cost in WASM (tests/bench/wasm_step.cpp), run by node with the host's files: with
# `scripts/web --bench` only (SPHDEMO_WEB_BENCH), in the single-thread build, beside its page.
option(SPHDEMO_WEB_BENCH "Build build-web/sphstep.js, the step benchmark for node" OFF)
if(SPHDEMO_WEB_BENCH)
  if(SPHDEMO_WEB_THREADS)
    set(STEP sphstep-mt)  # the worker pool's loops: main() on a pthread, the pool's workers started up front
  else()
    set(STEP sphstep)
  endif()
  add_executable(${STEP} "${CMAKE_SOURCE_DIR}/tests/bench/wasm_step.cpp")
  target_link_libraries(${STEP} PRIVATE sphsim)
  target_link_options(${STEP} PRIVATE -sENVIRONMENT=node -sNODERAWFS=1 -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2147483648)
  if(SPHDEMO_WEB_THREADS)
    target_link_options(${STEP} PRIVATE -sENVIRONMENT=node,worker -sPROXY_TO_PTHREAD=1 -sPTHREAD_POOL_SIZE=8 -sEXIT_RUNTIME=1)
  endif()
  if(SPHDEMO_WEB_OUT)
    set_target_properties(${STEP} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${SPHDEMO_WEB_OUT}")
  endif()
endif()
