#include "app/runtime/egl_context.hpp"

#include <cstring>

#include <glad/gl.h>
#include <EGL/egl.h>
#include <EGL/eglext.h>

namespace sph::app {

namespace {

std::string eglErrorText(const char* what) {
    char b[128];
    std::snprintf(b, sizeof b, "%s failed (EGL error 0x%04x)", what, static_cast<unsigned>(eglGetError()));
    return b;
}

bool hasExtension(const char* list, const char* name) {
    if (!list) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    }
    return false;
}

GLADapiproc loadProc(const char* name) { return reinterpret_cast<GLADapiproc>(eglGetProcAddress(name)); }

}  // namespace

std::unique_ptr<EglContext> EglContext::create(std::string& error) {
    const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    EGLDisplay dpy = EGL_NO_DISPLAY;
    if (hasExtension(clientExt, "EGL_MESA_platform_surfaceless")) {
        auto getPlatformDisplay =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (getPlatformDisplay) dpy = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    }
    if (dpy == EGL_NO_DISPLAY) dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (dpy == EGL_NO_DISPLAY) {
        error = "no EGL display (neither Mesa's surfaceless platform nor a default display)";
        return nullptr;
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(dpy, &major, &minor)) {
        error = eglErrorText("eglInitialize");
        return nullptr;
    }
    auto ctx = std::unique_ptr<EglContext>(new EglContext());
    ctx->display_ = dpy;
    if (!hasExtension(eglQueryString(dpy, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
        error = "EGL has no surfaceless contexts (EGL_KHR_surfaceless_context)";
        return nullptr;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
        error = eglErrorText("eglBindAPI(OpenGL)");
        return nullptr;
    }
    const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!eglChooseConfig(dpy, configAttribs, &config, 1, &configs) || configs == 0) config = nullptr;  // EGL_NO_CONFIG_KHR
    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext c = eglCreateContext(dpy, config, EGL_NO_CONTEXT, contextAttribs);
    if (c == EGL_NO_CONTEXT) {
        error = eglErrorText("creating an OpenGL 3.3 core context with EGL");
        return nullptr;
    }
    ctx->context_ = c;
    if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
        error = eglErrorText("eglMakeCurrent");
        return nullptr;
    }
    if (!gladLoadGL(loadProc)) {
        error = "could not load the OpenGL 3.3 functions through EGL";
        return nullptr;
    }
    return ctx;
}

EglContext::~EglContext() {
    if (display_) {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (context_) eglDestroyContext(display_, context_);
        eglTerminate(display_);
    }
}

std::string EglContext::describe() const {
    const auto str = [](GLenum e) {
        const auto* s = reinterpret_cast<const char*>(glGetString(e));
        return std::string(s ? s : "?");
    };
    return "OpenGL " + str(GL_VERSION) + ", " + str(GL_RENDERER);
}

}  // namespace sph::app
