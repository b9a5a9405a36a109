#include "render/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "render/embedded_shaders.hpp"
#include "render/half_float.hpp"

namespace sph::render {

namespace {

constexpr int kColormapTexels = 256;

GLuint makeColormapTexture(Colormap m) {
    std::array<std::uint8_t, 3 * kColormapTexels> texels{};
    for (int i = 0; i < kColormapTexels; ++i) {
        const glm::vec3 c = sampleColormap(m, static_cast<float>(i) / (kColormapTexels - 1));
        for (int k = 0; k < 3; ++k) texels[3 * i + k] = static_cast<std::uint8_t>(std::lround(255.0f * c[k]));
    }
    GLuint tex = 0;
    glGenTextures(1, &tex);
    // one row of a 2D texture (OpenGL ES, so WebGL2, has no 1D textures)
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, kColormapTexels, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return tex;
}

std::size_t positionBytes(std::size_t n) { return n * sizeof(glm::vec3); }  // the larger of the two formats

}  // namespace

Renderer::Renderer(glm::vec3 domainMin, glm::vec3 domainMax, std::size_t capacity)
    : particles_("particles", shaders::particles_vert, shaders::particles_frag),
      lines_("lines", shaders::lines_vert, shaders::lines_frag),
      floor_("floor", shaders::floor_vert, shaders::floor_frag),
      background_("background", shaders::background_vert, shaders::background_frag),
      surface_("surface", shaders::surface_vert, shaders::surface_frag),
      solid_("solid", shaders::surface_vert, shaders::solid_frag),
      waterSplat_("water_splat", shaders::particles_vert, shaders::water_splat_frag),
      waterFilter_("water_filter", shaders::fullscreen_vert, shaders::water_filter_frag),
      waterBlur_("water_blur", shaders::fullscreen_vert, shaders::water_blur_frag),
      waterShade_("water_shade", shaders::fullscreen_vert, shaders::water_shade_frag),
      waterMesh_("water_mesh", shaders::surface_vert, shaders::water_mesh_frag),
      water_(std::make_unique<WaterTargets>()) {
    createMesh(solids_);
    glGenVertexArrays(1, &markerVao_);
    glGenBuffers(1, &markerVbo_);
    glGenVertexArrays(1, &highlightVao_);
    glGenBuffers(1, &highlightVbo_);
    glGenVertexArrays(1, &diffuseVao_);
    glGenBuffers(1, &diffuseVbo_);
    GLfloat range[2] = {1.0f, 64.0f};
    glGetFloatv(GL_POINT_SIZE_RANGE, range);
    maxPointSize_ = range[1];

    glGenVertexArrays(1, &particleVao_);
    glGenBuffers(1, &positionVbo_);
    glGenBuffers(1, &scalarVbo_);
    glGenVertexArrays(1, &lineVao_);
    glGenBuffers(1, &lineVbo_);
    glGenVertexArrays(1, &floorVao_);
    glGenBuffers(1, &floorVbo_);
    glGenVertexArrays(1, &emptyVao_);
    glGenVertexArrays(1, &meshVao_);
    glGenBuffers(1, &meshPositionVbo_);
    glGenBuffers(1, &meshNormalVbo_);
    glGenBuffers(1, &meshIbo_);
    colormapTex_[0] = makeColormapTexture(Colormap::Viridis);
    colormapTex_[1] = makeColormapTexture(Colormap::CoolWarm);

    reserve(std::max<std::size_t>(capacity, 1));
    setDomain(domainMin, domainMax);
    checkGl("Renderer set-up");
}

Renderer::~Renderer() {
    glDeleteVertexArrays(1, &particleVao_);
    glDeleteVertexArrays(1, &lineVao_);
    glDeleteVertexArrays(1, &floorVao_);
    glDeleteVertexArrays(1, &emptyVao_);
    destroyMesh(solids_);
    glDeleteVertexArrays(1, &markerVao_);
    glDeleteBuffers(1, &markerVbo_);
    glDeleteVertexArrays(1, &highlightVao_);
    glDeleteBuffers(1, &highlightVbo_);
    glDeleteVertexArrays(1, &diffuseVao_);
    glDeleteBuffers(1, &diffuseVbo_);
    glDeleteVertexArrays(1, &meshVao_);
    const GLuint buffers[] = {positionVbo_, scalarVbo_, lineVbo_, floorVbo_, meshPositionVbo_, meshNormalVbo_, meshIbo_};
    glDeleteBuffers(7, buffers);
    glDeleteTextures(2, colormapTex_);
}

void Renderer::reserve(std::size_t capacity) {
    if (capacity <= capacity_) return;
    capacity_ = capacity;
    // Allocated once at capacity; each frame replaces only the live part (glBufferSubData).
    glBindBuffer(GL_ARRAY_BUFFER, positionVbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(positionBytes(capacity_)), nullptr, GL_STREAM_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, scalarVbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(capacity_ * sizeof(float)), nullptr, GL_STREAM_DRAW);
    glBindVertexArray(particleVao_);
    glBindBuffer(GL_ARRAY_BUFFER, scalarVbo_);
    glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glBindVertexArray(0);
    boundFormat_ = format_ == PositionFormat::Float32 ? PositionFormat::Half16 : PositionFormat::Float32;
    bindPositionFormat();
}

void Renderer::bindPositionFormat() {
    if (boundFormat_ == format_) return;
    glBindVertexArray(particleVao_);
    glBindBuffer(GL_ARRAY_BUFFER, positionVbo_);
    if (format_ == PositionFormat::Float32) {
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
    } else {
        glVertexAttribPointer(0, 3, GL_HALF_FLOAT, GL_FALSE, 4 * sizeof(std::uint16_t), nullptr);
    }
    glEnableVertexAttribArray(0);
    glBindVertexArray(0);
    boundFormat_ = format_;
}

void Renderer::setDomain(glm::vec3 lo, glm::vec3 hi) {
    min_ = lo;
    max_ = hi;
    // The wire box: 12 edges.
    std::array<glm::vec3, 24> edges{};
    int k = 0;
    for (int axis = 0; axis < 3; ++axis) {
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        for (int corner = 0; corner < 4; ++corner) {
            glm::vec3 p0 = lo, p1 = lo;
            p0[a] = p1[a] = (corner & 1) ? hi[a] : lo[a];
            p0[b] = p1[b] = (corner & 2) ? hi[b] : lo[b];
            p0[axis] = lo[axis];
            p1[axis] = hi[axis];
            edges[k++] = p0;
            edges[k++] = p1;
        }
    }
    glBindVertexArray(lineVao_);
    glBindBuffer(GL_ARRAY_BUFFER, lineVbo_);
    glBufferData(GL_ARRAY_BUFFER, sizeof edges, edges.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
    glEnableVertexAttribArray(0);

    // The floor: the footprint grown by a margin it fades out over, a hair below the domain's bottom.
    const float margin = 0.25f * glm::length(glm::vec2(hi - lo));
    const float z = lo.z - 1e-4f * (hi.z - lo.z);
    const std::array<glm::vec3, 4> quad{glm::vec3(lo.x - margin, lo.y - margin, z), glm::vec3(hi.x + margin, lo.y - margin, z),
                                        glm::vec3(lo.x - margin, hi.y + margin, z), glm::vec3(hi.x + margin, hi.y + margin, z)};
    glBindVertexArray(floorVao_);
    glBindBuffer(GL_ARRAY_BUFFER, floorVbo_);
    glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
    glEnableVertexAttribArray(0);
    glBindVertexArray(0);
}

void Renderer::uploadParticles(std::span<const glm::vec3> positions, std::span<const float> scalars) {
    reserve(positions.size());
    count_ = positions.size();
    boundsOf(positions, fluidMin_, fluidMax_);
    bindPositionFormat();
    glBindBuffer(GL_ARRAY_BUFFER, positionVbo_);
    if (format_ == PositionFormat::Float32) {
        uploadSubData(GL_ARRAY_BUFFER, positions.size_bytes(), positions.data());
    } else {
        packHalfPositions(positions, 0.5f * (min_ + max_), halfScratch_);
        uploadSubData(GL_ARRAY_BUFFER, halfScratch_.size() * sizeof(std::uint16_t), halfScratch_.data());
    }
    glBindBuffer(GL_ARRAY_BUFFER, scalarVbo_);
    if (scalars.size() == positions.size()) {
        uploadSubData(GL_ARRAY_BUFFER, scalars.size_bytes(), scalars.data());
    }
}

void Renderer::drawDiffuse(const FrameView& v, const ParticleStyle& style) {
    if (diffuseCounts_[0] + diffuseCounts_[1] + diffuseCounts_[2] == 0) return;
    // small depth-tested spheres: the water's surface (its depth is written) hides the bubbles below it
    useSpheres(v, 0.15f * style.look.spacing_m);
    glUniform3f(particles_.uniform("uOffset"), 0.0f, 0.0f, 0.0f);
    glUniform1i(particles_.uniform("uWater"), 2);
    glBindVertexArray(diffuseVao_);
    const glm::vec3 colours[3] = {{0.95f, 0.97f, 1.0f}, {0.92f, 0.94f, 0.96f}, {0.70f, 0.85f, 0.95f}};
    std::size_t first = 0;
    for (int k = 0; k < 3; ++k) {
        glUniform3f(particles_.uniform("uFlat"), colours[k].x, colours[k].y, colours[k].z);
        if (diffuseCounts_[static_cast<std::size_t>(k)] > 0)
            glDrawArrays(GL_POINTS, static_cast<GLint>(first), static_cast<GLsizei>(diffuseCounts_[static_cast<std::size_t>(k)]));
        first += diffuseCounts_[static_cast<std::size_t>(k)];
    }
}

void Renderer::drawBackground(const FrameView& v) {
    glViewport(v.originX, 0, v.width, v.height);
    glEnable(GL_SCISSOR_TEST);  // the clear stays inside this frame
    glScissor(v.originX, 0, v.width, v.height);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClearDepth(1.0);
    glDepthMask(GL_TRUE);  // the clear writes depth only through the mask
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glUseProgram(background_.id());
    glUniform3f(background_.uniform("uBottom"), 0.075f, 0.078f, 0.085f);
    glUniform3f(background_.uniform("uTop"), 0.22f, 0.225f, 0.235f);
    glBindVertexArray(emptyVao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

void Renderer::drawFloor(const glm::mat4& viewProj) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glUseProgram(floor_.id());
    glUniformMatrix4fv(floor_.uniform("uViewProj"), 1, GL_FALSE, glm::value_ptr(viewProj));
    glUniform2f(floor_.uniform("uMin"), min_.x, min_.y);
    glUniform2f(floor_.uniform("uMax"), max_.x, max_.y);
    glUniform1f(floor_.uniform("uGridStep_m"), 0.1f);
    glBindVertexArray(floorVao_);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    glDisable(GL_BLEND);
}

void Renderer::drawSolids(const FrameView& v) {
    if (solids_.indices == 0) return;
    glUseProgram(solid_.id());
    glUniformMatrix4fv(solid_.uniform("uView"), 1, GL_FALSE, glm::value_ptr(v.view));
    glUniformMatrix4fv(solid_.uniform("uProj"), 1, GL_FALSE, glm::value_ptr(v.projection));
    glBindVertexArray(solids_.vao);
    for (const SolidGroup& g : solidGroups_) {
        glUniform3f(solid_.uniform("uTint"), g.tint.x, g.tint.y, g.tint.z);
        glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(g.indexCount), GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(g.firstIndex * sizeof(std::uint32_t)));
    }
}

void Renderer::drawMesh(const FrameView& v, float alpha) {
    glUseProgram(surface_.id());
    glUniformMatrix4fv(surface_.uniform("uView"), 1, GL_FALSE, glm::value_ptr(v.view));
    glUniformMatrix4fv(surface_.uniform("uProj"), 1, GL_FALSE, glm::value_ptr(v.projection));
    glUniform1f(surface_.uniform("uAlpha"), alpha);
    glBindVertexArray(meshVao_);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(meshIndices_), GL_UNSIGNED_INT, nullptr);
}

void Renderer::useSpheres(const FrameView& v, float radius_m) {
    enableProgramPointSize();
    glUseProgram(particles_.id());
    glUniformMatrix4fv(particles_.uniform("uView"), 1, GL_FALSE, glm::value_ptr(v.view));
    glUniformMatrix4fv(particles_.uniform("uProj"), 1, GL_FALSE, glm::value_ptr(v.projection));
    const float pixelsPerUnit = 0.5f * static_cast<float>(v.height) / std::tan(0.5f * glm::radians(v.fovDeg));
    glUniform1f(particles_.uniform("uPixelsPerUnitAtOne"), pixelsPerUnit);
    glUniform1f(particles_.uniform("uMaxPointSize"), maxPointSize_);
    glUniform1f(particles_.uniform("uRadius_m"), radius_m);
}

void Renderer::setSpriteUniforms(const GlProgram& p, const FrameView& v, float radius_m, int targetHeight, const ParticleStyle& style) {
    enableProgramPointSize();
    glUseProgram(p.id());
    glUniformMatrix4fv(p.uniform("uView"), 1, GL_FALSE, glm::value_ptr(v.view));
    glUniformMatrix4fv(p.uniform("uProj"), 1, GL_FALSE, glm::value_ptr(v.projection));
    const float pixelsPerUnit = 0.5f * static_cast<float>(targetHeight) / std::tan(0.5f * glm::radians(v.fovDeg));
    glUniform1f(p.uniform("uPixelsPerUnitAtOne"), pixelsPerUnit);
    glUniform1f(p.uniform("uMaxPointSize"), maxPointSize_);
    glUniform1f(p.uniform("uRadius_m"), radius_m);
    const glm::vec3 offset = format_ == PositionFormat::Half16 ? 0.5f * (min_ + max_) : glm::vec3(0.0f);
    glUniform3f(p.uniform("uOffset"), offset.x, offset.y, offset.z);
    glUniform2f(p.uniform("uRange"), style.rangeMin, style.rangeMax);
}

void Renderer::drawParticles(const FrameView& v, const ParticleStyle& style) {
    useSpheres(v, style.radius_m);
    const glm::vec3 offset = format_ == PositionFormat::Half16 ? 0.5f * (min_ + max_) : glm::vec3(0.0f);
    glUniform3f(particles_.uniform("uOffset"), offset.x, offset.y, offset.z);
    glUniform2f(particles_.uniform("uRange"), style.rangeMin, style.rangeMax);
    glUniform1i(particles_.uniform("uWater"), style.water ? 1 : 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, colormapTex_[style.colormap == Colormap::Viridis ? 0 : 1]);
    glUniform1i(particles_.uniform("uColormap"), 0);
    glBindVertexArray(particleVao_);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(count_));
}

void Renderer::drawHighlights(const FrameView& v, const ParticleStyle& style) {
    if (highlightRanges_.empty()) return;
    // X-ray: each group shows through the fluid and the groups before it (depth cleared), in depth
    // order within itself; full-precision positions, a little larger than the particles they mark
    useSpheres(v, 1.15f * style.radius_m);
    glUniform3f(particles_.uniform("uOffset"), 0.0f, 0.0f, 0.0f);
    glUniform1i(particles_.uniform("uWater"), 2);
    glBindVertexArray(highlightVao_);
    for (const Range& g : highlightRanges_) {
        glClear(GL_DEPTH_BUFFER_BIT);
        glUniform3f(particles_.uniform("uFlat"), g.colour.x, g.colour.y, g.colour.z);
        glDrawArrays(GL_POINTS, static_cast<GLint>(g.first), static_cast<GLsizei>(g.count));
    }
}

void Renderer::drawLines(const glm::mat4& viewProj) {
    glUseProgram(lines_.id());
    glUniformMatrix4fv(lines_.uniform("uViewProj"), 1, GL_FALSE, glm::value_ptr(viewProj));
    glUniform4f(lines_.uniform("uColour"), 0.72f, 0.75f, 0.80f, 1.0f);
    glBindVertexArray(lineVao_);
    glDrawArrays(GL_LINES, 0, 24);
    if (!markerRanges_.empty()) {
        glDisable(GL_DEPTH_TEST);  // markers and arrows show through the water
        glBindVertexArray(markerVao_);
        for (const Range& g : markerRanges_) {
            glUniform4f(lines_.uniform("uColour"), g.colour.x, g.colour.y, g.colour.z, 1.0f);
            glDrawArrays(GL_LINES, static_cast<GLint>(g.first), static_cast<GLsizei>(g.count));
        }
        glEnable(GL_DEPTH_TEST);
    }
}

void Renderer::draw(const FrameView& v, const ParticleStyle& style, const FrameContent& content) {
    drawBackground(v);
    const int left = std::clamp(v.sceneLeft, 0, v.width - 1);
    glViewport(v.originX + left, 0, v.width - left, v.height);
    const glm::mat4 viewProj = v.projection * v.view;
    const bool meshWater = content.water && content.surface && !content.particles && meshIndices_ > 0;
    if (meshWater || (content.water && !content.surface && count_ > 0)) {
        drawWater(v, style, meshWater);  // the scene without the fluid, then the water over it, depth written
    } else {
        drawFloor(viewProj);
        drawSolids(v);
        const bool mesh = content.surface && meshIndices_ > 0;
        if (mesh && !content.particles) drawMesh(v, 1.0f);
        if (content.particles && count_ > 0) drawParticles(v, style);
        if (mesh && content.particles) {
            // Translucent over the particles: blended, depth-tested against them, not writing depth.
            glEnable(GL_BLEND);
            glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
            glDepthMask(GL_FALSE);
            drawMesh(v, 0.45f);
            glDepthMask(GL_TRUE);
            glDisable(GL_BLEND);
        }
    }
    drawDiffuse(v, style);
    drawHighlights(v, style);
    drawLines(viewProj);
    glBindVertexArray(0);
    glUseProgram(0);
    glDisable(GL_SCISSOR_TEST);
}

void boundsOf(std::span<const glm::vec3> points, glm::vec3& lo, glm::vec3& hi) {
    lo = glm::vec3(std::numeric_limits<float>::max());
    hi = glm::vec3(std::numeric_limits<float>::lowest());
    for (const glm::vec3& p : points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
}

void readPixelsUpright(int width, int height, std::vector<std::uint8_t>& rgb) {
    const std::size_t row = 3 * static_cast<std::size_t>(width);
    rgb.resize(row * static_cast<std::size_t>(height));
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
    // GL's rows run bottom to top; images run top to bottom.
    std::vector<std::uint8_t> tmp(row);
    for (int y = 0; y < height / 2; ++y) {
        std::uint8_t* a = rgb.data() + row * static_cast<std::size_t>(y);
        std::uint8_t* b = rgb.data() + row * static_cast<std::size_t>(height - 1 - y);
        std::copy(a, a + row, tmp.data());
        std::copy(b, b + row, a);
        std::copy(tmp.data(), tmp.data() + row, b);
    }
}

OffscreenTarget::OffscreenTarget(int width, int height) : width_(width), height_(height) {
    glGenFramebuffers(1, &fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glGenRenderbuffers(1, &colour_);
    glBindRenderbuffer(GL_RENDERBUFFER, colour_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
    glGenRenderbuffers(1, &depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);  // as a window's: same depth rounding
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw GlError("the offscreen framebuffer (" + std::to_string(width) + "x" + std::to_string(height) +
                      ") is incomplete");
    }
    checkGl("OffscreenTarget");
}

OffscreenTarget::~OffscreenTarget() {
    glDeleteFramebuffers(1, &fbo_);
    glDeleteRenderbuffers(1, &colour_);
    glDeleteRenderbuffers(1, &depth_);
}

void OffscreenTarget::bind() const { glBindFramebuffer(GL_FRAMEBUFFER, fbo_); }

}  // namespace sph::render
