// The water drawing mode (FrameContent::water): screen-space fluid rendering after van der Laan, Green
// & Sainz 2009 and Green 2010, with Truong & Yuksel's narrow-range depth filter (2018).
//  1. the scene without the fluid (background, floor, solids) into a colour and a depth texture;
//  2. sphere depth splats: each fragment's eye-space depth into a float target, nearest wins;
//  3. thickness: the spheres' chords added up at half the depth's resolution, blurred (and the colour
//     quantity weighted by them);
//  4. the depth filter, x then y, `filterPasses` times;
//  5. shading into the caller's framebuffer: normals from the smoothed depth, Fresnel between a sky's
//     reflection and the refracted, absorbed scene, a specular highlight; depth written, so the wire box,
//     the markers and the highlights that follow are hidden by the water as by anything else.
// Passes 2-4 run at 1/divisor of the view's resolution; their cost is per pixel, except the splats'.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <vector>

#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>

#include "render/renderer.hpp"

namespace sph::render {

namespace {

constexpr float kFar = 1e5f;  // "no water here", eye-space metres (the shaders' kFar)

/// Times what it spans when asked to (glFinish first and at the end: llvmpipe's GPU is the CPU).
class PassClock {
public:
    PassClock(bool on, double& into) : on_(on), into_(into) {
        if (on_) {
            glFinish();
            t0_ = std::chrono::steady_clock::now();
        }
    }
    ~PassClock() {
        if (!on_) return;
        glFinish();
        into_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count();
    }
    PassClock(const PassClock&) = delete;
    PassClock& operator=(const PassClock&) = delete;

private:
    bool on_;
    double& into_;
    std::chrono::steady_clock::time_point t0_;
};

void bindTexture(int unit, GLenum target, GLuint texture) {
    glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
    glBindTexture(target, texture);
}

/// One separable pass pair of the bound program (its source on unit 0, `uDirection` its step): x from
/// textures[0] into fbos[1], then y from textures[1] back into fbos[0].
void separablePasses(const GlProgram& p, const GLuint (&fbos)[2], const GLuint (&textures)[2], int w, int h) {
    for (int k = 0; k < 2; ++k) {
        glBindFramebuffer(GL_FRAMEBUFFER, fbos[1 - k]);
        bindTexture(0, GL_TEXTURE_2D, textures[k]);
        glUniform2f(p.uniform("uDirection"), k == 0 ? 1.0f / static_cast<float>(w) : 0.0f, k == 0 ? 0.0f : 1.0f / static_cast<float>(h));
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
}

}  // namespace

std::array<int, 4> Renderer::waterRectangle(const FrameView& v, glm::vec3 lo, glm::vec3 hi, int w, int margin) const {
    int x0 = 0, y0 = 0, x1 = w, y1 = v.height;
    const glm::mat4 viewProj = v.projection * v.view;
    float sx0 = 1e9f, sy0 = 1e9f, sx1 = -1e9f, sy1 = -1e9f;
    for (int k = 0; k < 8; ++k) {
        const glm::vec4 c = viewProj * glm::vec4((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z, 1.0f);
        if (c.w <= 1e-4f) return {x0, y0, x1, y1};  // a corner behind the eye: the whole view
        sx0 = std::min(sx0, c.x / c.w);
        sx1 = std::max(sx1, c.x / c.w);
        sy0 = std::min(sy0, c.y / c.w);
        sy1 = std::max(sy1, c.y / c.w);
    }
    const auto px = [](float ndc, int size) { return (0.5f * ndc + 0.5f) * static_cast<float>(size); };
    x0 = std::clamp(static_cast<int>(std::floor(px(sx0, w))) - margin, 0, w);
    x1 = std::clamp(static_cast<int>(std::ceil(px(sx1, w))) + margin, 0, w);
    y0 = std::clamp(static_cast<int>(std::floor(px(sy0, v.height))) - margin, 0, v.height);
    y1 = std::clamp(static_cast<int>(std::ceil(px(sy1, v.height))) + margin, 0, v.height);
    return {x0, y0, x1, y1};
}

void Renderer::scissorWater(int targetWidth, int targetHeight) const {
    // the rectangle in a target of another resolution, rounded outwards
    const float sx = static_cast<float>(targetWidth) / static_cast<float>(water_->width());
    const float sy = static_cast<float>(targetHeight) / static_cast<float>(water_->height());
    const int x0 = static_cast<int>(std::floor(static_cast<float>(waterRect_[0]) * sx));
    const int y0 = static_cast<int>(std::floor(static_cast<float>(waterRect_[1]) * sy));
    const int x1 = static_cast<int>(std::ceil(static_cast<float>(waterRect_[2]) * sx));
    const int y1 = static_cast<int>(std::ceil(static_cast<float>(waterRect_[3]) * sy));
    glEnable(GL_SCISSOR_TEST);
    glScissor(x0, y0, std::max(x1 - x0, 0), std::max(y1 - y0, 0));
}

void Renderer::drawWater(const FrameView& v, const ParticleStyle& style, bool mesh) {
    GLint target = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
    const int left = std::clamp(v.sceneLeft, 0, v.width - 1);
    const int w = v.width - left, h = v.height;
    water_->resize(w, h, std::clamp(style.look.divisor, 1, 8));
    // The passes after the splats run only over the particles' bounding box on screen, grown by what
    // the thickness blur reaches (4 of its texels); outside it there is no water.
    const float r = style.look.splatRadius_m();
    waterRect_ = mesh ? waterRectangle(v, meshMin_, meshMax_, w, 10 * std::clamp(style.look.divisor, 1, 8) + 2)
                      : waterRectangle(v, fluidMin_ - glm::vec3(r), fluidMax_ + glm::vec3(r), w,
                                       10 * std::clamp(style.look.divisor, 1, 8) + 2);
    {
        PassClock clock(profiling_, waterTimings_.scene);
        drawWaterScene(v, w, h);
    }
    {
        PassClock clock(profiling_, waterTimings_.depth);
        if (mesh) drawWaterMesh(v, 0);
        else drawWaterSplats(v, style, 0);
    }
    {
        PassClock clock(profiling_, waterTimings_.thickness);
        if (mesh) drawWaterMesh(v, 1);
        else drawWaterSplats(v, style, 1);
        blurThickness();
    }
    {
        PassClock clock(profiling_, waterTimings_.filter);
        if (!mesh) filterWater(v, style);  // the mesh is smooth already, and its normals are its own
    }
    PassClock clock(profiling_, waterTimings_.shade);
    shadeWater(v, style, static_cast<GLuint>(target), left, mesh);
    checkGl("the water passes");
}

void Renderer::drawWaterScene(const FrameView& v, int w, int h) {
    glBindFramebuffer(GL_FRAMEBUFFER, water_->sceneFbo);
    FrameView local = v;
    local.originX = 0;
    local.sceneLeft = 0;
    local.width = w;
    local.height = h;
    drawBackground(local);
    glDisable(GL_SCISSOR_TEST);
    drawFloor(v.projection * v.view);
    drawSolids(v);
}

std::pair<int, int> Renderer::beginWaterPass(int pass, bool normals) {
    const int rw = pass == 0 ? water_->reducedWidth() : water_->thickWidth();
    const int rh = pass == 0 ? water_->reducedHeight() : water_->thickHeight();
    glViewport(0, 0, rw, rh);
    if (pass == 0) {
        glBindFramebuffer(GL_FRAMEBUFFER, water_->depthFbo);
        const GLenum both[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
        if (normals) glDrawBuffers(2, both);
        glClearColor(kFar, 0.0f, 0.0f, 1.0f);
        glClearDepth(1.0);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glDisable(GL_BLEND);
    } else {
        glBindFramebuffer(GL_FRAMEBUFFER, water_->thickFbo[0]);
        glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        glDisable(GL_DEPTH_TEST);
        glEnable(GL_BLEND);
        glBlendFunc(GL_ONE, GL_ONE);  // the chords add up
    }
    return {rw, rh};
}

void Renderer::drawWaterSplats(const FrameView& v, const ParticleStyle& style, int pass) {
    const auto [rw, rh] = beginWaterPass(pass, false);
    const float r = std::max(style.look.splatRadius_m(), 1e-6f), a = style.look.spacing_m;
    setSpriteUniforms(waterSplat_, v, r, rh, style);
    glUniform1i(waterSplat_.uniform("uPass"), pass);
    glUniform1f(waterSplat_.uniform("uChordScale"), a * a * a / (4.18879f * r * r * r));
    glUniform2f(waterSplat_.uniform("uTargetSize"), static_cast<float>(rw), static_cast<float>(rh));
    bindTexture(1, GL_TEXTURE_2D, water_->sceneDepth);
    glUniform1i(waterSplat_.uniform("uSceneDepth"), 1);
    glBindVertexArray(particleVao_);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(count_));
    glDisable(GL_BLEND);
}

/// The depth and thickness passes for the surface mesh (water_mesh.frag).
void Renderer::drawWaterMesh(const FrameView& v, int pass) {
    glDisable(GL_CULL_FACE);
    const auto [rw, rh] = beginWaterPass(pass, true);
    glUseProgram(waterMesh_.id());
    glUniformMatrix4fv(waterMesh_.uniform("uView"), 1, GL_FALSE, glm::value_ptr(v.view));
    glUniformMatrix4fv(waterMesh_.uniform("uProj"), 1, GL_FALSE, glm::value_ptr(v.projection));
    glUniform1i(waterMesh_.uniform("uPass"), pass);
    glUniform2f(waterMesh_.uniform("uTargetSize"), static_cast<float>(rw), static_cast<float>(rh));
    const glm::vec3 centre = 0.5f * (meshMin_ + meshMax_);
    glUniform1f(waterMesh_.uniform("uReference_m"), -(v.view * glm::vec4(centre, 1.0f)).z);
    bindTexture(1, GL_TEXTURE_2D, water_->sceneDepth);
    glUniform1i(waterMesh_.uniform("uSceneDepth"), 1);
    glBindVertexArray(meshVao_);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(meshIndices_), GL_UNSIGNED_INT, nullptr);
    glDisable(GL_BLEND);
    if (pass == 0) {
        const GLenum first[] = {GL_COLOR_ATTACHMENT0};
        glDrawBuffers(1, first);
    }
}

/// Blurs the thickness: x into [1] (cleared first: outside the rectangle nothing is drawn), y back into [0].
void Renderer::blurThickness() {
    const int rw = water_->thickWidth(), rh = water_->thickHeight();
    glViewport(0, 0, rw, rh);
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glBindFramebuffer(GL_FRAMEBUFFER, water_->thickFbo[1]);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    scissorWater(rw, rh);
    glUseProgram(waterBlur_.id());
    glUniform1i(waterBlur_.uniform("uSource"), 0);
    glBindVertexArray(emptyVao_);
    separablePasses(waterBlur_, water_->thickFbo, water_->thickTex, rw, rh);
    glDisable(GL_SCISSOR_TEST);
}

void Renderer::filterWater(const FrameView& v, const ParticleStyle& style) {
    const int rw = water_->reducedWidth(), rh = water_->reducedHeight();
    glViewport(0, 0, rw, rh);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    // [1] cleared to "no water" first: outside the rectangle the passes write nothing
    glBindFramebuffer(GL_FRAMEBUFFER, water_->filterFbo[1]);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(kFar, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    scissorWater(rw, rh);
    glUseProgram(waterFilter_.id());
    glUniform1i(waterFilter_.uniform("uDepth"), 0);
    glUniform1i(waterFilter_.uniform("uMode"), style.look.filter == WaterFilter::NarrowRange ? 0 : 1);
    const float r = style.look.splatRadius_m();
    glUniform1f(waterFilter_.uniform("uWorldRadius_m"), style.look.filterRadius * r);
    glUniform1f(waterFilter_.uniform("uPixelsAtOne"), 0.5f * static_cast<float>(rh) / std::tan(0.5f * glm::radians(v.fovDeg)));
    glUniform1f(waterFilter_.uniform("uRange_m"), 4.0f * r);
    // the largest radius in this target's pixels: a fixed fraction of its height, so the look does not
    // change with the resolution (at 720 lines: 24 taps a side)
    glUniform1i(waterFilter_.uniform("uMaxRadius"), std::clamp(rh / 15, 2, 48));
    glBindVertexArray(emptyVao_);
    for (int pass = 0; pass < std::max(style.look.filterPasses, 0); ++pass)
        separablePasses(waterFilter_, water_->filterFbo, water_->depthTex, rw, rh);
    glDisable(GL_SCISSOR_TEST);
}

void Renderer::shadeWater(const FrameView& v, const ParticleStyle& style, GLuint target, int left, bool mesh) {
    glBindFramebuffer(GL_FRAMEBUFFER, target);  // read too: the caller reads its pixels back
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    const int w = v.width - left;
    glViewport(v.originX + left, 0, w, v.height);
    // the scene again, straight into the target (cheaper than the shading pass over the whole view)
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    drawFloor(v.projection * v.view);
    drawSolids(v);
    const auto [x0, y0, x1, y1] = waterRect_;
    if (x1 <= x0 || y1 <= y0) return;
    glEnable(GL_SCISSOR_TEST);
    glScissor(v.originX + left + x0, y0, x1 - x0, y1 - y0);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_ALWAYS);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glUseProgram(waterShade_.id());
    bindTexture(0, GL_TEXTURE_2D, water_->sceneColour);
    bindTexture(1, GL_TEXTURE_2D, water_->sceneDepth);
    bindTexture(2, GL_TEXTURE_2D, water_->depthTex[0]);
    bindTexture(3, GL_TEXTURE_2D, water_->thickTex[0]);
    bindTexture(4, GL_TEXTURE_2D, colormapTex_[style.colormap == Colormap::Viridis ? 0 : 1]);
    bindTexture(5, GL_TEXTURE_2D, water_->normalTex);
    const char* names[] = {"uSceneColour", "uSceneDepth", "uWaterDepth", "uThickness", "uColormap", "uNormals"};
    for (int k = 0; k < 6; ++k) glUniform1i(waterShade_.uniform(names[k]), k);
    glUniform1i(waterShade_.uniform("uMeshNormals"), mesh ? 1 : 0);
    glUniformMatrix4fv(waterShade_.uniform("uProj"), 1, GL_FALSE, glm::value_ptr(v.projection));
    const glm::mat3 viewToWorld = glm::transpose(glm::mat3(v.view));
    glUniformMatrix3fv(waterShade_.uniform("uViewToWorld"), 1, GL_FALSE, glm::value_ptr(viewToWorld));
    glUniform2f(waterShade_.uniform("uTexel"), 1.0f / static_cast<float>(water_->reducedWidth()),
                1.0f / static_cast<float>(water_->reducedHeight()));
    glUniform3f(waterShade_.uniform("uWaterColour"), style.look.colour.x, style.look.colour.y, style.look.colour.z);
    glUniform1f(waterShade_.uniform("uClarity_m"), style.look.clarity_m);
    glUniform1i(waterShade_.uniform("uTint"), style.water || mesh ? 0 : 1);  // the mesh carries no quantity
    const glm::vec3 light = glm::normalize(glm::vec3(0.35f, 0.55f, 0.75f));  // particles.frag's key light
    glUniform3f(waterShade_.uniform("uLightView"), light.x, light.y, light.z);
    glUniform1f(waterShade_.uniform("uRefraction"), 0.12f);
    glBindVertexArray(emptyVao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthFunc(GL_LESS);
    glScissor(v.originX, 0, v.width, v.height);
    bindTexture(0, GL_TEXTURE_2D, 0);
}

std::vector<float> Renderer::readWaterDepth(int& width, int& height) const {
    width = water_->reducedWidth();
    height = water_->reducedHeight();
    std::vector<float> d(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), kFar);
    if (width == 0 || water_->filterFbo[0] == 0) return d;
    GLint bound = 0;
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &bound);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, water_->filterFbo[0]);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, width, height, GL_RED, GL_FLOAT, d.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(bound));
    return d;
}

}  // namespace sph::render
