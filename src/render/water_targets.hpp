#pragma once
// The offscreen targets of the water drawing mode (renderer_water.cpp): the scene without the fluid
// (colour and depth textures, the 3D view's size), the fluid's eye-space depth and its filtered copy
// (float, at the quality's fraction of that size, with a depth buffer for the nearest sphere), and the
// thickness (two channels, float, half that fraction, two textures for its blur). Reallocated only when
// the size or the fraction changes.

#include <glad/gl.h>

namespace sph::render {

class WaterTargets {
public:
    WaterTargets() = default;
    ~WaterTargets();
    WaterTargets(const WaterTargets&) = delete;
    WaterTargets& operator=(const WaterTargets&) = delete;

    /// Sizes the targets for a view of `width` x `height` pixels with the fluid's passes at 1/`divisor`.
    void resize(int width, int height, int divisor);
    [[nodiscard]] int width() const { return width_; }
    [[nodiscard]] int height() const { return height_; }
    [[nodiscard]] int reducedWidth() const { return rw_; }
    [[nodiscard]] int reducedHeight() const { return rh_; }
    /// The thickness at half the depth's resolution again: it is smooth, and additive sprites are the dearest pass.
    [[nodiscard]] int thickWidth() const { return tw_; }
    [[nodiscard]] int thickHeight() const { return th_; }

    GLuint sceneFbo = 0, sceneColour = 0, sceneDepth = 0;
    GLuint depthFbo = 0, depthTex[2] = {0, 0}, depthBuffer = 0;  ///< depthFbo draws into depthTex[0] (and normalTex)
    GLuint normalTex = 0;  ///< the surface mesh's view-space normals (its second colour attachment)
    GLuint filterFbo[2] = {0, 0};                                ///< filterFbo[k] draws into depthTex[k]
    GLuint thickFbo[2] = {0, 0}, thickTex[2] = {0, 0};

private:
    void release();
    int width_ = 0, height_ = 0, divisor_ = 0, rw_ = 0, rh_ = 0, tw_ = 0, th_ = 0;
};

}  // namespace sph::render
