#pragma once
// A scalar field sampled on a regular grid, with the grid cut into bricks of kBrick^3 cells. Only
// active bricks hold samples worth visiting: the surface passes cost what the fluid covers, not what
// the box around it does.

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace sph::surface {

struct ScalarGrid {
    static constexpr int kBrick = 8;  ///< cells per brick edge

    glm::vec3 origin{0.0f};  ///< position of sample (0, 0, 0), m
    float step = 1.0f;       ///< sample spacing, m
    glm::ivec3 dims{0};      ///< samples along x, y, z
    std::vector<float> values;          ///< dims.x * dims.y * dims.z, x fastest; 0 where nothing was sampled
    glm::ivec3 bricks{0};               ///< bricks along x, y, z (covering the cells)
    std::vector<std::uint8_t> active;   ///< per brick: 1 if its cells may cross the surface

    /// Sets the grid to cover [lo, hi] with the given step, all values 0, no brick active.
    void reset(glm::vec3 lo, glm::vec3 hi, float step);
    [[nodiscard]] std::size_t index(int i, int j, int k) const {
        return static_cast<std::size_t>(i) + static_cast<std::size_t>(dims.x) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(dims.y) * static_cast<std::size_t>(k));
    }
    [[nodiscard]] float at(int i, int j, int k) const { return values[index(i, j, k)]; }
    [[nodiscard]] glm::vec3 point(int i, int j, int k) const { return origin + step * glm::vec3(i, j, k); }
    [[nodiscard]] std::size_t brickIndex(int bi, int bj, int bk) const {
        return static_cast<std::size_t>(bi) + static_cast<std::size_t>(bricks.x) * (static_cast<std::size_t>(bj) + static_cast<std::size_t>(bricks.y) * static_cast<std::size_t>(bk));
    }
    /// Whether cell (i, j, k) (its lower corner sample) lies in an active brick.
    [[nodiscard]] bool cellActive(int i, int j, int k) const {
        if (i < 0 || j < 0 || k < 0 || i >= dims.x - 1 || j >= dims.y - 1 || k >= dims.z - 1) return false;
        return active[brickIndex(i / kBrick, j / kBrick, k / kBrick)] != 0;
    }
    [[nodiscard]] std::size_t activeBrickCount() const;
};

}  // namespace sph::surface
