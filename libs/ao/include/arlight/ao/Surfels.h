#pragma once
// Surfels: the oriented discs of Bunnell's dynamic ambient occlusion (GPU Gems 2, ch. 14), one per
// welded vertex of a triangle mesh, stored as structure of arrays for the vectorised inner loops.
//
// Conventions:
//  - Vertices at the same position (split only by UV or normal seams; within WELD_TOLERANCE of the
//    bounding-box diagonal, so that rounding in the file does not split them) are welded into one
//    surfel, so the occlusion has no seams; `vertexToSurfel` maps a mesh vertex to its surfel.
//  - A surfel's area is one third of the area of each adjacent triangle; its normal is the
//    area-weighted sum of the adjacent face normals, normalised. Degenerate (zero-area, or two equal
//    welded corners) triangles contribute nothing; a surfel with no area has area 0 and normal +Y, so
//    it neither casts shadow nor has NaN anywhere.
//  - A triangle may be partly see-through (a cut-out leaf, glass): its opacity in [0, 1] (1 by default)
//    scales the area it gives its corners and its exact form factor in the triangle near field, so that
//    what a material's alpha removes casts no occlusion (render: ObjectMesh, io::triangleOpacity).
//  - Topology (welding and triangle lists) is built once; `update` recomputes positions, normals and
//    areas from new vertex positions of the same mesh (a deforming mesh), in O(n).

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace arlight::ao {

/// Vertices closer than this fraction of the mesh's bounding-box diagonal are one surfel.
inline constexpr float WELD_TOLERANCE = 1e-6f;

class Surfels {
  public:
    Surfels() = default;
    /// Welds the mesh's vertices by position and computes the surfels. `indices` are triangles (a
    /// multiple of 3, each < positions.size()) and positions finite; `triangleOpacity` is empty (all
    /// opaque) or one value in [0, 1] per triangle of `indices`; throws Error otherwise.
    Surfels(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
            std::span<const float> triangleOpacity = {});

    /// Recomputes positions, normals and areas for moved vertices (same count and topology).
    void update(std::span<const glm::vec3> positions);

    /// True when there are no surfels.
    bool empty() const { return mArea.empty(); }
    /// Number of surfels (welded vertices).
    std::size_t size() const { return mArea.size(); }
    /// Number of mesh vertices the surfels were built from.
    std::size_t vertexCount() const { return mVertexToSurfel.size(); }

    // Structure of arrays, one entry per surfel (world units, unit normals).
    const std::vector<float>& px() const { return mPx; }
    const std::vector<float>& py() const { return mPy; }
    const std::vector<float>& pz() const { return mPz; }
    const std::vector<float>& nx() const { return mNx; }
    const std::vector<float>& ny() const { return mNy; }
    const std::vector<float>& nz() const { return mNz; }
    /// Disc area (world units squared).
    const std::vector<float>& area() const { return mArea; }

    /// Surfel position and normal as vectors.
    glm::vec3 position(std::size_t i) const { return {mPx[i], mPy[i], mPz[i]}; }
    glm::vec3 normal(std::size_t i) const { return {mNx[i], mNy[i], mNz[i]}; }

    /// Mesh vertex -> surfel.
    const std::vector<std::uint32_t>& vertexToSurfel() const { return mVertexToSurfel; }
    /// Triangles over surfel indices, degenerate ones (two equal corners) removed.
    const std::vector<std::uint32_t>& triangles() const { return mTriangles; }
    /// The opacity of each of triangles() (1: opaque).
    const std::vector<float>& triangleOpacity() const { return mTriangleOpacity; }
    /// Triangles adjacent to surfel s: adjacentTriangles()[adjacencyOffsets()[s] .. [s+1]).
    const std::vector<std::uint32_t>& adjacencyOffsets() const { return mAdjOffsets; }
    const std::vector<std::uint32_t>& adjacentTriangles() const { return mAdjTriangles; }

    /// Per-surfel values scattered back to mesh vertex order.
    std::vector<float> toVertices(std::span<const float> perSurfel) const;

  private:
    std::vector<float> mPx, mPy, mPz, mNx, mNy, mNz, mArea, mTriangleOpacity;
    std::vector<std::uint32_t> mVertexToSurfel, mSurfelToVertex, mTriangles, mAdjOffsets, mAdjTriangles;
};

}  // namespace arlight::ao
