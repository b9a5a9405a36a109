# Writes OUT: a header with one std::string_view per shader file in FILES (name.vert -> name_vert).
# Each file starts with the desktop's "#version 330 core" line; HEADER (optional) replaces it: the
# browser build's GLSL ES 3.00 header (cmake/web.cmake), "|" separating its lines. Only that header
# differs between the targets.
set(text "#pragma once\n// Generated from shaders/ by cmake/embed_shaders.cmake: do not edit.\n#include <string_view>\nnamespace sph::render::shaders {\n")
foreach(f IN LISTS FILES)
  get_filename_component(name "${f}" NAME)
  string(REPLACE "." "_" var "${name}")
  file(READ "${f}" src)
  if(NOT src MATCHES "^#version 330 core\n")
    message(FATAL_ERROR "${f}: its first line must be '#version 330 core' (the header the web build replaces)")
  endif()
  if(DEFINED HEADER AND NOT HEADER STREQUAL "")
    string(REPLACE "|" "\n" header "${HEADER}")
    string(REGEX REPLACE "^#version 330 core\n" "${header}\n" src "${src}")
  endif()
  string(APPEND text "inline constexpr std::string_view ${var} = R\"glsl(${src})glsl\";\n")
endforeach()
string(APPEND text "}  // namespace sph::render::shaders\n")
file(WRITE "${OUT}" "${text}")
