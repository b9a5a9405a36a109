#pragma once
// The browser build's GL (cmake/web.cmake puts this folder first on the include path): OpenGL ES 3.0,
// which WebGL2 is, under the names the renderer uses with the desktop's glad loader. The functions
// are emscripten's own (no loader), and the few desktop-only names the renderer uses map onto their ES
// counterparts here, so the renderer's sources serve both targets.
#include <GLES3/gl3.h>

#define GLAD_GL_ES 1
// GL_PROGRAM_POINT_SIZE: ES always takes gl_PointSize (enableProgramPointSize in gl_program.hpp).
#define GL_PROGRAM_POINT_SIZE 0x8642
// the point size range has only its aliased form in ES
#define GL_POINT_SIZE_RANGE GL_ALIASED_POINT_SIZE_RANGE

inline void glClearDepth(double depth) { glClearDepthf(static_cast<GLfloat>(depth)); }
