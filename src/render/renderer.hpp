#pragma once
// Draws a frame of the demo: background, floor, the domain's wire box and the particles as lit sphere
// impostors. Takes plain arrays (positions, one colour scalar per particle) and knows nothing of the
// solver or of the UI. Needs a current OpenGL 3.3 core context with glad loaded.

#include <cstddef>
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include <glad/gl.h>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "render/colormap.hpp"
#include "render/gl_program.hpp"
#include "render/water_targets.hpp"

namespace sph::render {

/// How particle positions go to the GPU: 12 bytes per particle, or 8 (GL_HALF_FLOAT, relative to the
/// domain's centre: about 0.25 mm resolution in a 1 m box).
enum class PositionFormat { Float32, Half16 };

/// What a frame shows.
struct FrameContent {
    bool particles = true;
    bool surface = false;  ///< the uploaded mesh; translucent over the particles when both are shown
    bool water = false;    ///< the particles as a screen-space water surface (renderer_water.cpp) instead of spheres;
                           ///< with `surface` and not `particles`: the mesh shaded as the same water
};

/// The depth filter of the water mode.
enum class WaterFilter { NarrowRange, Bilateral };

/// How the water mode looks and what it costs: its passes (depth, thickness, filter) run at
/// 1/`divisor` of the view's resolution (1 full, 2 half, 4 quarter).
struct WaterLook {
    glm::vec3 colour{0.10f, 0.45f, 0.70f};  ///< what is left of white light after `clarity_m` of water
    float clarity_m = 0.25f;                ///< the depth at which the water's colour is reached (Beer-Lambert)
    WaterFilter filter = WaterFilter::NarrowRange;
    int divisor = 1;
    int filterPasses = 2;      ///< x-then-y passes of the depth filter
    float filterRadius = 4.0f; ///< the filter's radius, particle radii (in pixels from the size at each depth)
    float spacing_m = 0.02f;   ///< the particles' spacing: thickness counts the volume each one stands for
    float splatSpacings = 0.75f; ///< the spheres' radius in the water's passes, spacings (from 0.71 a lattice seen face on has no holes)
    [[nodiscard]] float splatRadius_m() const { return splatSpacings * spacing_m; }
};

/// Milliseconds each pass of the last water frame took (filled only with Renderer::setProfiling(true):
/// each pass then ends with glFinish, which a real frame does not).
struct WaterTimings {
    double scene = 0, depth = 0, thickness = 0, filter = 0, shade = 0;
    [[nodiscard]] double total() const { return scene + depth + thickness + filter + shade; }
};

struct ParticleStyle {
    bool water = false;                  ///< plain water colour instead of the colour map
    Colormap colormap = Colormap::Viridis;
    float rangeMin = 0.0f;               ///< scalar at the map's first colour
    float rangeMax = 1.0f;               ///< ... and at its last
    float radius_m = 0.01f;              ///< sphere radius, world metres
    WaterLook look;                      ///< the water mode's look (FrameContent::water)
};

struct FrameView {
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    float fovDeg = 45.0f;
    int width = 1;   ///< viewport, pixels
    int height = 1;
    int sceneLeft = 0;  ///< the 3D view fills x in [sceneLeft, width) (e.g. right of a panel); the background all
    int originX = 0;    ///< the frame's left edge in the framebuffer (side-by-side views); nothing outside it is touched
};

class Renderer {
public:
    /// `capacity`: particles the buffers hold (allocated once; reserve() grows them for a larger scene).
    Renderer(glm::vec3 domainMin, glm::vec3 domainMax, std::size_t capacity);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    void setDomain(glm::vec3 domainMin, glm::vec3 domainMax);
    void reserve(std::size_t capacity);
    [[nodiscard]] std::size_t capacity() const { return capacity_; }
    void setPositionFormat(PositionFormat f) { format_ = f; }
    [[nodiscard]] PositionFormat positionFormat() const { return format_; }

    /// Sends the live particles (only these bytes) to the GPU. `scalars` is empty or one per position.
    /// More particles than the capacity grows the buffers first.
    void uploadParticles(std::span<const glm::vec3> positions, std::span<const float> scalars);
    [[nodiscard]] std::size_t particleCount() const { return count_; }

    /// Sends a triangle mesh (positions m, unit normals, three indices per triangle). Buffers start at a
    /// capacity and grow by half again when a mesh does not fit: re-allocation is rare, uploads are
    /// glBufferSubData of the used part.
    void uploadMesh(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                    std::span<const std::uint32_t> indices);
    [[nodiscard]] std::size_t meshTriangles() const { return meshIndices_ / 3; }
    [[nodiscard]] std::size_t meshVertexCapacity() const { return meshVertexCap_; }

    /// The solids (obstacles, bodies) as one opaque triangle mesh in world coordinates, drawn before the
    /// particles; `tints` is one RGB colour per vertex group: vertex k takes tints[groupOf[k]].
    struct SolidGroup {
        std::size_t firstIndex = 0, indexCount = 0;
        glm::vec3 tint{0.62f, 0.58f, 0.52f};
    };
    void uploadSolids(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                      std::span<const std::uint32_t> indices, std::vector<SolidGroup> groups);
    [[nodiscard]] std::size_t solidTriangles() const { return solids_.indices / 3; }
    /// The foam effect's diffuse particles, grouped by kind (counts: spray, foam, bubbles), drawn as small
    /// sprites over the fluid in every mode: spray and foam white, bubbles pale blue. Empty: none.
    void uploadDiffuse(std::span<const glm::vec3> positions, const std::array<std::size_t, 3>& counts);
    /// Line segments (pairs of world points) drawn over everything in `colour`: the mouse force's marker.
    /// Empty: none.
    void setMarker(std::span<const glm::vec3> segments, glm::vec3 colour);
    /// Several groups of segments, each in its colour (the marker and the inspector's arrows).
    struct LineGroup {
        std::vector<glm::vec3> segments;
        glm::vec3 colour{1.0f};
    };
    void setMarkers(const std::vector<LineGroup>& groups);
    /// Particles drawn again in a flat colour, a little larger than the others, through everything
    /// drawn before them (the inspected particle's neighbours, then the particle itself). Empty: none.
    struct HighlightGroup {
        std::vector<glm::vec3> positions;
        glm::vec3 colour{1.0f};
    };
    void setHighlights(const std::vector<HighlightGroup>& groups);

    /// Draws into the bound framebuffer (viewport set from `v`).
    void draw(const FrameView& v, const ParticleStyle& style, const FrameContent& content = {});
    /// Times each water pass (a glFinish after each: for benchmarks, not for frames people watch).
    void setProfiling(bool on) { profiling_ = on; }
    [[nodiscard]] const WaterTimings& waterTimings() const { return waterTimings_; }
    /// The last water frame's smoothed eye-space depth (metres; 1e5 where there is no water), rows bottom
    /// to top, at the passes' resolution (`width` x `height` set): what the normals are made from.
    std::vector<float> readWaterDepth(int& width, int& height) const;

private:
    void buildStatic();
    // the passes of draw(), in order
    void drawBackground(const FrameView& v);
    void drawFloor(const glm::mat4& viewProj);
    void drawSolids(const FrameView& v);
    void drawMesh(const FrameView& v, float alpha);
    /// The sphere impostors' program with the view's matrices and point size (particles, highlights).
    void useSpheres(const FrameView& v, float radius_m);
    /// `p`'s sprite uniforms (particles.vert) for a target `targetHeight` pixels high.
    void setSpriteUniforms(const GlProgram& p, const FrameView& v, float radius_m, int targetHeight, const ParticleStyle& style);
    // the water mode's passes (renderer_water.cpp)
    /// `mesh`: the surface mesh in the water's passes instead of the particles' spheres.
    void drawWater(const FrameView& v, const ParticleStyle& style, bool mesh);
    void drawWaterScene(const FrameView& v, int w, int h);
    void drawWaterSplats(const FrameView& v, const ParticleStyle& style, int pass);
    void drawWaterMesh(const FrameView& v, int pass);
    /// Binds and clears pass 0's depth target (with the mesh's normals as a second attachment when
    /// `normals`) or pass 1's thickness target (additive); returns its size.
    std::pair<int, int> beginWaterPass(int pass, bool normals);
    void filterWater(const FrameView& v, const ParticleStyle& style);
    void blurThickness();
    void shadeWater(const FrameView& v, const ParticleStyle& style, GLuint target, int left, bool mesh);
    /// The particles' bounding box on screen (x0, y0, x1, y1 in the view's pixels, y up), grown by `margin`.
    [[nodiscard]] std::array<int, 4> waterRectangle(const FrameView& v, glm::vec3 lo, glm::vec3 hi, int w, int margin) const;
    /// Scissors to waterRect_ scaled to a target of the given size.
    void scissorWater(int targetWidth, int targetHeight) const;
    std::array<int, 4> waterRect_{0, 0, 0, 0};
    void drawParticles(const FrameView& v, const ParticleStyle& style);
    void drawHighlights(const FrameView& v, const ParticleStyle& style);
    void drawDiffuse(const FrameView& v, const ParticleStyle& style);
    void drawLines(const glm::mat4& viewProj);
    void bindPositionFormat();
    struct MeshBuffers {
        GLuint vao = 0, positions = 0, normals = 0, ibo = 0;
        std::size_t vertexCap = 0, indexCap = 0, indices = 0;
    };
    static void createMesh(MeshBuffers& m);
    static void destroyMesh(MeshBuffers& m);
    static void fillMesh(MeshBuffers& m, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                         std::span<const std::uint32_t> indices);

    GlProgram particles_, lines_, floor_, background_, surface_, solid_;
    GlProgram waterSplat_, waterFilter_, waterBlur_, waterShade_, waterMesh_;
    glm::vec3 meshMin_{0.0f}, meshMax_{0.0f};  ///< the uploaded mesh's bounding box
    std::unique_ptr<WaterTargets> water_;
    bool profiling_ = false;
    WaterTimings waterTimings_;
    MeshBuffers solids_;
    std::vector<SolidGroup> solidGroups_;
    GLuint markerVao_ = 0, markerVbo_ = 0;
    std::size_t markerCap_ = 0;
    struct Range {
        std::size_t first = 0, count = 0;
        glm::vec3 colour{1.0f};
    };
    std::vector<Range> markerRanges_, highlightRanges_;
    GLuint highlightVao_ = 0, highlightVbo_ = 0;
    GLuint diffuseVao_ = 0, diffuseVbo_ = 0;
    std::size_t diffuseCap_ = 0;
    std::array<std::size_t, 3> diffuseCounts_{0, 0, 0};
    std::size_t highlightCap_ = 0;
    GLuint meshVao_ = 0, meshPositionVbo_ = 0, meshNormalVbo_ = 0, meshIbo_ = 0;
    std::size_t meshVertexCap_ = 0, meshIndexCap_ = 0, meshIndices_ = 0;
    GLuint particleVao_ = 0, positionVbo_ = 0, scalarVbo_ = 0;
    GLuint lineVao_ = 0, lineVbo_ = 0, floorVao_ = 0, floorVbo_ = 0, emptyVao_ = 0;
    GLuint colormapTex_[2] = {0, 0};
    std::size_t capacity_ = 0;
    std::size_t count_ = 0;
    PositionFormat format_ = PositionFormat::Float32;
    PositionFormat boundFormat_ = PositionFormat::Float32;
    glm::vec3 min_{0.0f}, max_{1.0f};
    glm::vec3 fluidMin_{0.0f}, fluidMax_{0.0f};  ///< the uploaded particles' bounding box (the water's shading rectangle)
    float maxPointSize_ = 64.0f;
    std::vector<std::uint16_t> halfScratch_;
};

/// The bounding box of `points` (lo > hi for none): what the water's passes are scissored to.
void boundsOf(std::span<const glm::vec3> points, glm::vec3& lo, glm::vec3& hi);

/// Reads the bound framebuffer's colour (RGB, 8 bits) into `rgb`, rows top to bottom (upright image).
void readPixelsUpright(int width, int height, std::vector<std::uint8_t>& rgb);

/// A colour + depth framebuffer to draw into without a window (headless frames, tests).
class OffscreenTarget {
public:
    OffscreenTarget(int width, int height);
    ~OffscreenTarget();
    OffscreenTarget(const OffscreenTarget&) = delete;
    OffscreenTarget& operator=(const OffscreenTarget&) = delete;
    void bind() const;
    [[nodiscard]] int width() const { return width_; }
    [[nodiscard]] int height() const { return height_; }

private:
    GLuint fbo_ = 0, colour_ = 0, depth_ = 0;
    int width_, height_;
};

}  // namespace sph::render
