#pragma once
// Marching cubes (Lorensen & Cline 1987, "Marching cubes: a high resolution 3D surface construction
// algorithm"), with Paul Bourke's corner and edge numbering and his 256-case edge table.
//
// Design. The triangle table is not typed in: it is generated once from a rule on the cube's faces.
// On each face the crossing edges are joined by segments; where a face is ambiguous (two diagonal
// corners inside) the inside corners are always cut off separately. The rule depends only on the face's
// four corners, so two cells sharing a face draw the same segments there, and the mesh is watertight in
// every case -- including the ambiguous ones where the 1987 table can leave holes (Duerst 1988). The
// segments, oriented so the inside lies on a fixed side, chain into closed loops, one per surface piece
// in the cell; each loop is cut into triangles, counter-clockwise seen from outside, with no diagonal
// between two vertices on one face (so no mesh edge can belong to four triangles). The edge table
// is geometry, so it equals Bourke's (tested); a random field full of ambiguous faces gives a closed
// 2-manifold (tested).
//
// A vertex is made once per grid edge and shared by every cell that uses it (indexed mesh): edges are
// owned by their lower grid point, vertex numbers come from a prefix sum in grid order, so the mesh is
// the same for any thread count.

#include <array>
#include <cstdint>
#include <vector>

#include "surface/mesh.hpp"
#include "surface/scalar_grid.hpp"

namespace sph::surface {

/// Bourke's edge table: bit e of kEdgeTable(c) is set when edge e crosses the surface in case c
/// (bit k of c set = corner k inside).
[[nodiscard]] std::uint16_t edgeTable(int cubeCase);
/// The triangles of case c as edge numbers, three per triangle, ending with -1.
[[nodiscard]] const std::array<std::int8_t, 25>& triangleTable(int cubeCase);

/// Triangulates {x : f(x) = iso} of `grid` into `out` (its buffers are reused). Inside is f > iso;
/// normals are -grad f (central differences), so they point out of the inside. Only cells of active
/// bricks are visited.
void marchingCubes(const ScalarGrid& grid, float iso, Mesh& out);

}  // namespace sph::surface
