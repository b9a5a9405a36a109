#include "render/water_targets.hpp"

#include <algorithm>
#include <string>

#include "render/gl_program.hpp"

namespace sph::render {

namespace {

GLuint makeTexture(GLint internal, GLenum format, GLenum type, int w, int h, GLint filter) {
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glTexImage2D(GL_TEXTURE_2D, 0, internal, w, h, 0, format, type, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return t;
}

GLuint makeFbo(GLuint colour, GLuint depthTexture, GLuint depthRenderbuffer, const char* what) {
    GLuint f = 0;
    glGenFramebuffers(1, &f);
    glBindFramebuffer(GL_FRAMEBUFFER, f);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour, 0);
    if (depthTexture != 0) glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depthTexture, 0);
    if (depthRenderbuffer != 0) glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depthRenderbuffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw GlError(std::string("the water's ") + what + " target is incomplete");
    return f;
}

}  // namespace

WaterTargets::~WaterTargets() { release(); }

void WaterTargets::release() {
    const GLuint fbos[] = {sceneFbo, depthFbo, filterFbo[0], filterFbo[1], thickFbo[0], thickFbo[1]};
    glDeleteFramebuffers(6, fbos);
    const GLuint textures[] = {sceneColour, sceneDepth, depthTex[0], depthTex[1], thickTex[0], thickTex[1], normalTex};
    glDeleteTextures(7, textures);
    glDeleteRenderbuffers(1, &depthBuffer);
    sceneFbo = sceneColour = sceneDepth = depthFbo = depthBuffer = normalTex = 0;
    for (int k = 0; k < 2; ++k) depthTex[k] = filterFbo[k] = thickFbo[k] = thickTex[k] = 0;
    width_ = height_ = divisor_ = rw_ = rh_ = tw_ = th_ = 0;
}

void WaterTargets::resize(int width, int height, int divisor) {
    width = std::max(width, 1);
    height = std::max(height, 1);
    if (width == width_ && height == height_ && divisor == divisor_) return;
    GLint bound = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
    release();
    width_ = width;
    height_ = height;
    divisor_ = divisor;
    rw_ = std::max(1, width / divisor);
    rh_ = std::max(1, height / divisor);
    tw_ = std::max(1, rw_ / 2);
    th_ = std::max(1, rh_ / 2);
    sceneColour = makeTexture(GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, width, height, GL_LINEAR);
    sceneDepth = makeTexture(GL_DEPTH_COMPONENT24, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, width, height, GL_NEAREST);
    sceneFbo = makeFbo(sceneColour, sceneDepth, 0, "scene");
    for (int k = 0; k < 2; ++k) {
        depthTex[k] = makeTexture(GL_R32F, GL_RED, GL_FLOAT, rw_, rh_, GL_NEAREST);
        thickTex[k] = makeTexture(GL_RG16F, GL_RG, GL_FLOAT, tw_, th_, GL_LINEAR);
    }
    glGenRenderbuffers(1, &depthBuffer);
    glBindRenderbuffer(GL_RENDERBUFFER, depthBuffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, rw_, rh_);
    depthFbo = makeFbo(depthTex[0], 0, depthBuffer, "depth");
    normalTex = makeTexture(GL_RGBA16F, GL_RGBA, GL_FLOAT, rw_, rh_, GL_NEAREST);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, normalTex, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw GlError("the water's depth target is incomplete");
    for (int k = 0; k < 2; ++k) {
        filterFbo[k] = makeFbo(depthTex[k], 0, 0, "filter");
        thickFbo[k] = makeFbo(thickTex[k], 0, 0, "thickness");
    }
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(bound));
    checkGl("WaterTargets::resize");
}

}  // namespace sph::render
