// The renderer's uploads of what changes per frame or per scene besides the particles: the surface
// mesh, the solids, the markers and highlights, the foam's diffuse particles (renderer.hpp).
#include <algorithm>
#include <limits>
#include <utility>

#include "render/renderer.hpp"

namespace sph::render {

void Renderer::uploadMesh(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                          std::span<const std::uint32_t> indices) {
    glBindVertexArray(meshVao_);
    if (positions.size() > meshVertexCap_) {
        meshVertexCap_ = std::max(positions.size() + positions.size() / 2, std::size_t{4096});
        glBindBuffer(GL_ARRAY_BUFFER, meshPositionVbo_);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(meshVertexCap_ * sizeof(glm::vec3)), nullptr, GL_STREAM_DRAW);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
        glEnableVertexAttribArray(0);
        glBindBuffer(GL_ARRAY_BUFFER, meshNormalVbo_);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(meshVertexCap_ * sizeof(glm::vec3)), nullptr, GL_STREAM_DRAW);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
        glEnableVertexAttribArray(1);
    }
    if (indices.size() > meshIndexCap_) {
        meshIndexCap_ = std::max(indices.size() + indices.size() / 2, std::size_t{3 * 8192});
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, meshIbo_);  // recorded in the VAO
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(meshIndexCap_ * sizeof(std::uint32_t)), nullptr,
                     GL_STREAM_DRAW);
    }
    glBindBuffer(GL_ARRAY_BUFFER, meshPositionVbo_);
    uploadSubData(GL_ARRAY_BUFFER, positions.size_bytes(), positions.data());
    glBindBuffer(GL_ARRAY_BUFFER, meshNormalVbo_);
    uploadSubData(GL_ARRAY_BUFFER, normals.size_bytes(), normals.data());
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, meshIbo_);
    uploadSubData(GL_ELEMENT_ARRAY_BUFFER, indices.size_bytes(), indices.data());
    glBindVertexArray(0);
    meshIndices_ = indices.size();
    boundsOf(positions, meshMin_, meshMax_);
}

void Renderer::createMesh(MeshBuffers& m) {
    glGenVertexArrays(1, &m.vao);
    glGenBuffers(1, &m.positions);
    glGenBuffers(1, &m.normals);
    glGenBuffers(1, &m.ibo);
}

void Renderer::destroyMesh(MeshBuffers& m) {
    glDeleteVertexArrays(1, &m.vao);
    glDeleteBuffers(1, &m.positions);
    glDeleteBuffers(1, &m.normals);
    glDeleteBuffers(1, &m.ibo);
}

void Renderer::fillMesh(MeshBuffers& m, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                        std::span<const std::uint32_t> indices) {
    glBindVertexArray(m.vao);
    if (positions.size() > m.vertexCap || m.vertexCap == 0) {
        m.vertexCap = std::max(positions.size() + positions.size() / 2, std::size_t{1024});
        glBindBuffer(GL_ARRAY_BUFFER, m.positions);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertexCap * sizeof(glm::vec3)), nullptr, GL_STREAM_DRAW);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
        glEnableVertexAttribArray(0);
        glBindBuffer(GL_ARRAY_BUFFER, m.normals);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertexCap * sizeof(glm::vec3)), nullptr, GL_STREAM_DRAW);
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
        glEnableVertexAttribArray(1);
    }
    if (indices.size() > m.indexCap || m.indexCap == 0) {
        m.indexCap = std::max(indices.size() + indices.size() / 2, std::size_t{3 * 1024});
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.indexCap * sizeof(std::uint32_t)), nullptr, GL_STREAM_DRAW);
    }
    glBindBuffer(GL_ARRAY_BUFFER, m.positions);
    uploadSubData(GL_ARRAY_BUFFER, positions.size_bytes(), positions.data());
    glBindBuffer(GL_ARRAY_BUFFER, m.normals);
    uploadSubData(GL_ARRAY_BUFFER, normals.size_bytes(), normals.data());
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
    uploadSubData(GL_ELEMENT_ARRAY_BUFFER, indices.size_bytes(), indices.data());
    glBindVertexArray(0);
    m.indices = indices.size();
}

void Renderer::uploadSolids(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                            std::span<const std::uint32_t> indices, std::vector<SolidGroup> groups) {
    if (indices.empty()) {
        solids_.indices = 0;
        solidGroups_.clear();
        return;
    }
    fillMesh(solids_, positions, normals, indices);
    solidGroups_ = std::move(groups);
}

namespace {

/// Concatenates the groups' points into `vbo` (attribute 0 of `vao`, growing it as needed) and returns
/// each group's range.
template <class Group, class Points>
std::vector<std::pair<std::size_t, std::size_t>> fillPoints(GLuint vao, GLuint vbo, std::size_t& cap, const std::vector<Group>& groups,
                                                            Points points) {
    std::vector<glm::vec3> all;
    std::vector<std::pair<std::size_t, std::size_t>> ranges;
    for (const Group& g : groups) {
        ranges.emplace_back(all.size(), points(g).size());
        all.insert(all.end(), points(g).begin(), points(g).end());
    }
    if (all.empty()) return ranges;
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    if (all.size() > cap) {
        cap = all.size() + 64;
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(cap * sizeof(glm::vec3)), nullptr, GL_STREAM_DRAW);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
        glEnableVertexAttribArray(0);
    }
    uploadSubData(GL_ARRAY_BUFFER, all.size() * sizeof(glm::vec3), all.data());
    glBindVertexArray(0);
    return ranges;
}

}  // namespace

void Renderer::setMarker(std::span<const glm::vec3> segments, glm::vec3 colour) {
    setMarkers({LineGroup{std::vector<glm::vec3>(segments.begin(), segments.end()), colour}});
}

void Renderer::setMarkers(const std::vector<LineGroup>& groups) {
    const auto r = fillPoints(markerVao_, markerVbo_, markerCap_, groups, [](const LineGroup& g) -> const auto& { return g.segments; });
    markerRanges_.clear();
    for (std::size_t k = 0; k < groups.size(); ++k)
        if (r[k].second > 0) markerRanges_.push_back({r[k].first, r[k].second, groups[k].colour});
}

void Renderer::uploadDiffuse(std::span<const glm::vec3> positions, const std::array<std::size_t, 3>& counts) {
    diffuseCounts_ = counts;
    if (positions.empty()) {
        diffuseCounts_ = {0, 0, 0};
        return;
    }
    glBindVertexArray(diffuseVao_);
    glBindBuffer(GL_ARRAY_BUFFER, diffuseVbo_);
    if (positions.size() > diffuseCap_) {
        diffuseCap_ = positions.size() + positions.size() / 2;
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(diffuseCap_ * sizeof(glm::vec3)), nullptr, GL_STREAM_DRAW);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
        glEnableVertexAttribArray(0);
    }
    uploadSubData(GL_ARRAY_BUFFER, positions.size_bytes(), positions.data());
    glBindVertexArray(0);
}

void Renderer::setHighlights(const std::vector<HighlightGroup>& groups) {
    const auto r = fillPoints(highlightVao_, highlightVbo_, highlightCap_, groups,
                              [](const HighlightGroup& g) -> const auto& { return g.positions; });
    highlightRanges_.clear();
    for (std::size_t k = 0; k < groups.size(); ++k)
        if (r[k].second > 0) highlightRanges_.push_back({r[k].first, r[k].second, groups[k].colour});
}

}  // namespace sph::render
