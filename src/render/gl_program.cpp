#include "render/gl_program.hpp"

#include <utility>

namespace sph::render {

namespace {

GLuint compile(GLenum type, std::string_view name, std::string_view source) {
    const GLuint s = glCreateShader(type);
    const char* text = source.data();
    const auto length = static_cast<GLint>(source.size());
    glShaderSource(s, 1, &text, &length);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        glDeleteShader(s);
        throw GlError("shader " + std::string(name) + (type == GL_VERTEX_SHADER ? ".vert" : ".frag") +
                      " does not compile: " + log);
    }
    return s;
}

}  // namespace

GlProgram::GlProgram(std::string_view name, std::string_view vs, std::string_view fs) {
    const GLuint v = compile(GL_VERTEX_SHADER, name, vs);
    const GLuint f = compile(GL_FRAGMENT_SHADER, name, fs);
    id_ = glCreateProgram();
    glAttachShader(id_, v);
    glAttachShader(id_, f);
    glLinkProgram(id_);
    glDeleteShader(v);
    glDeleteShader(f);
    GLint ok = 0;
    glGetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048] = {};
        glGetProgramInfoLog(id_, sizeof log, nullptr, log);
        glDeleteProgram(id_);
        id_ = 0;
        throw GlError("shader program " + std::string(name) + " does not link: " + log);
    }
}

GlProgram::~GlProgram() {
    if (id_) glDeleteProgram(id_);
}

GlProgram& GlProgram::operator=(GlProgram&& o) noexcept {
    std::swap(id_, o.id_);
    return *this;
}

void checkGl(const char* where) {
    GLenum first = glGetError();
    if (first == GL_NO_ERROR) return;
    while (glGetError() != GL_NO_ERROR) {
    }
    char b[96];
    std::snprintf(b, sizeof b, "OpenGL error 0x%04x in %s", first, where);
    throw GlError(b);
}

std::string rendererName() {
#ifdef GLAD_GL_ES
    // WebGL masks GL_RENDERER ("WebKit WebGL"); the unmasked name (WEBGL_debug_renderer_info) tells
    // whether the browser draws with SwiftShader on the CPU. A browser without it records an error,
    // drained here.
    constexpr GLenum kUnmaskedRenderer = 0x9246;
    const auto* unmasked = reinterpret_cast<const char*>(glGetString(kUnmaskedRenderer));
    while (glGetError() != GL_NO_ERROR) {
    }
    if (unmasked && *unmasked) return unmasked;
#endif
    const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return name ? std::string(name) : std::string();
}

bool isSoftwareRenderer() {
    const std::string n = rendererName();
    for (const char* soft : {"llvmpipe", "softpipe", "SwiftShader"})
        if (n.find(soft) != std::string::npos) return true;
    return false;
}

}  // namespace sph::render
