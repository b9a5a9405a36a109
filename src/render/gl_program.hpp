#pragma once
// A linked GLSL program from embedded sources; compile and link errors throw with the shader's log.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include <glad/gl.h>

namespace sph::render {

class GlError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class GlProgram {
public:
    GlProgram() = default;
    GlProgram(std::string_view name, std::string_view vertexSource, std::string_view fragmentSource);
    ~GlProgram();
    GlProgram(const GlProgram&) = delete;
    GlProgram& operator=(const GlProgram&) = delete;
    GlProgram(GlProgram&& o) noexcept : id_(o.id_) { o.id_ = 0; }
    GlProgram& operator=(GlProgram&& o) noexcept;

    [[nodiscard]] GLuint id() const { return id_; }
    [[nodiscard]] GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }

private:
    GLuint id_ = 0;
};

/// The current context's GL_RENDERER, and whether it rasterises on the CPU (Mesa's llvmpipe or
/// softpipe, SwiftShader): there every pixel a pass touches costs the cores the solver needs.
[[nodiscard]] std::string rendererName();
[[nodiscard]] bool isSoftwareRenderer();

/// Lets vertex shaders set gl_PointSize: a switch on the desktop, always on in OpenGL ES (WebGL2),
/// whose GL (src/render/gles) has no such switch.
inline void enableProgramPointSize() {
#ifndef GLAD_GL_ES
    glEnable(GL_PROGRAM_POINT_SIZE);
#endif
}

/// Replaces the first `bytes` of the bound buffer; nothing for none (WebGL2 reads a length of 0 as
/// "all of the source", which for emscripten's heap overflows the buffer).
inline void uploadSubData(GLenum target, std::size_t bytes, const void* data) {
    if (bytes > 0) glBufferSubData(target, 0, static_cast<GLsizeiptr>(bytes), data);
}

/// Throws GlError naming `where` if the GL reports an error (glGetError drained).
void checkGl(const char* where);

}  // namespace sph::render
