# The app room: command line, frame loop, output. Wiring only.
add_library(sphapp STATIC
  assets.cpp
  cli.cpp
  headless.cpp
)
target_include_directories(sphapp PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(sphapp PUBLIC sphsim CLI11::CLI11)
target_compile_definitions(sphapp PRIVATE
  SPHDEMO_ASSET_DIR="${SPHDEMO_ASSET_DIR}"
  SPHDEMO_VERSION="${PROJECT_VERSION}")

add_executable(sphdemo main.cpp)
target_link_libraries(sphdemo PRIVATE sphapp)
set_target_properties(sphdemo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
