cmake_minimum_required(VERSION 3.25)
project(sphdemo VERSION 0.2.0 LANGUAGES C CXX
        DESCRIPTION "Real-time weakly compressible SPH fluid demo")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SPHDEMO_NATIVE "Optimise for this machine's CPU (-march=native)" ON)
option(SPHDEMO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SPHDEMO_BUILD_BENCH "Build the Google Benchmark executable sphbench" ON)
option(SPHDEMO_FUZZ "Build the libFuzzer target scene_fuzzer (clang; ASan + UBSan; scripts/fuzz)" OFF)
set(SPHDEMO_SANITIZE "" CACHE STRING "Sanitizer build (scripts/sanitize): address (ASan + UBSan) or thread (TSan)")
set_property(CACHE SPHDEMO_SANITIZE PROPERTY STRINGS "" address thread)

if(EMSCRIPTEN)
  include(cmake/web.cmake)  # the browser's page: the same sources, Debian's emscripten (scripts/web)
  return()
endif()

# Every dependency is a Debian package (see README.md, "Dependencies"); nothing is downloaded.
find_package(OpenMP REQUIRED)
find_package(glm REQUIRED)            # libglm-dev: vector maths (header-only, no GL)
find_package(tomlplusplus REQUIRED)   # libtomlplusplus-dev: scene files
find_package(CLI11 REQUIRED)          # libcli11-dev: command line
find_package(glfw3 3.3 REQUIRED)      # libglfw3-dev: the window, its GL context and input
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)      # libegl-dev: headless GL contexts (Mesa surfaceless)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # libimgui-dev: the panel (+ GLFW and OpenGL3 backends)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)      # libstb-dev: PNG writing (stb_image_write)

add_compile_options(-Wall -Wextra -Wpedantic)
if(SPHDEMO_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-march=native)
  # 256-bit vectors: the neighbour loops run over rows of ~20-300 candidates, where AVX-512's wider
  # masked tails cost more than they gain (measured: hydrostatic 8.3 -> 5.7 ms/step, lecture 155 -> 192).
  add_compile_options(-mprefer-vector-width=256)
endif()
# sqrt without errno lets the neighbour loops vectorise; no other fast-math (NaN checks must work).
add_compile_options($<$<CONFIG:Release>:-fno-math-errno>)

if(SPHDEMO_FUZZ)
  # Coverage for libFuzzer and the sanitizers on everything the fuzzer reaches (scripts/fuzz).
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer -fno-sanitize-recover=undefined -Wno-pass-failed)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SPHDEMO_SANITIZE STREQUAL "address")
  # Any report fails the test that ran into it (UBSan does not recover; ASan and LSan end the process).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(SPHDEMO_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT SPHDEMO_SANITIZE STREQUAL "")
  message(FATAL_ERROR "SPHDEMO_SANITIZE='${SPHDEMO_SANITIZE}': allowed: address, thread (or empty)")
endif()

set(SPHDEMO_ASSET_DIR "${CMAKE_SOURCE_DIR}/assets")

# The GL loader, generated with Debian's glad (see third_party/glad/README.md). Compiled without our
# warning flags: it is generated code.
add_library(glad STATIC third_party/glad/src/gl.c)
target_include_directories(glad SYSTEM PUBLIC third_party/glad/include)
set_target_properties(glad PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(glad PRIVATE -w)

add_subdirectory(src/sim)
add_subdirectory(src/surface)
add_subdirectory(src/render)
add_subdirectory(src/app)

if(SPHDEMO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SPHDEMO_FUZZ)
  add_executable(scene_fuzzer tests/fuzz/scene_fuzzer.cpp tests/fuzz/scene_input.cpp)
  target_link_libraries(scene_fuzzer PRIVATE sphsim)
  target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
endif()
