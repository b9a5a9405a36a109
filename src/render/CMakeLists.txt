# src/render: OpenGL drawing only (no ImGui, no solver internals). Shaders from /shaders are embedded
# into the library at build time, so the binary runs from any folder.
set(SHADER_DIR "${CMAKE_SOURCE_DIR}/shaders")
file(GLOB SHADER_FILES CONFIGURE_DEPENDS "${SHADER_DIR}/*.vert" "${SHADER_DIR}/*.frag")
set(EMBEDDED "${CMAKE_CURRENT_BINARY_DIR}/generated/render/embedded_shaders.hpp")
add_custom_command(
  OUTPUT "${EMBEDDED}"
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBEDDED} "-DFILES=${SHADER_FILES}" "-DHEADER=${SPHDEMO_SHADER_HEADER}" -P "${CMAKE_SOURCE_DIR}/cmake/embed_shaders.cmake"
  DEPENDS ${SHADER_FILES} "${CMAKE_SOURCE_DIR}/cmake/embed_shaders.cmake"
  VERBATIM
  COMMENT "Embedding shaders")

add_library(sphrender STATIC
  camera.cpp colormap.cpp gl_program.cpp half_float.cpp renderer.cpp renderer_uploads.cpp renderer_water.cpp water_targets.cpp "${EMBEDDED}")
target_include_directories(sphrender PUBLIC "${CMAKE_SOURCE_DIR}/src" PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(sphrender PUBLIC glad glm::glm)
