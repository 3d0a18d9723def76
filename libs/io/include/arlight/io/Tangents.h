#pragma once
// Tangent frames for normal maps: MikkTSpace (Mikkelsen 2008), the algorithm that bakers (Blender,
// Substance, xNormal) encode normal maps with and that glTF asks a reader to use when a file has no
// TANGENT. A normal map decodes right only with the tangents it was baked against, so this follows the
// reference implementation's rules step by step (docs/gltf.md), not a simpler per-triangle average:
//
//   1. corners with identical position, normal and texture coordinate are one vertex;
//   2. each triangle's tangent and bitangent are its position derivatives along u and v, normalised, with
//      the orientation of its texture mapping (mirrored UVs flip it);
//   3. at each vertex, the triangles that share it, are connected through edges around it and have the
//      same orientation form a group; a group's tangent is the sum of its triangles' tangents projected
//      on the vertex's tangent plane, weighted by the angle of each triangle at the vertex;
//   4. triangles without area in position are skipped and take the tangent of another corner at their
//      vertex; triangles without area in texture space join a neighbouring group without adding to it.
//
// Texture coordinates are taken with v up (v' = 1 - v, Blender's convention, in which bakers compute
// them); the result is glTF's TANGENT: bitangent = w * cross(normal, tangent).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "arlight/io/Mesh.h"

namespace arlight::io {

/// Computes MikkTSpace tangents (Mesh::tangents, sized to the vertices) for the triangles of the listed
/// primitives, each from the texture-coordinate set of its material's normal texture. A vertex whose
/// corners get different tangents (at a UV seam or a mirror line) is split into one vertex per tangent;
/// the other attributes are copied. Tangents already set for other vertices are kept; vertices with none
/// get (1, 0, 0, 1).
void generateTangents(Mesh& mesh, std::span<const std::size_t> primitives);

/// The MikkTSpace tangent of each corner of the triangles `indices` (3 per triangle) over per-vertex
/// positions, unit normals and texture coordinates (as stored, v down), without any splitting: the core of
/// generateTangents, exposed for tests.
std::vector<glm::vec4> mikkTSpaceCorners(std::span<const glm::vec3> positions,
                                         std::span<const glm::vec3> normals, std::span<const glm::vec2> uvs,
                                         std::span<const std::uint32_t> indices);

}  // namespace arlight::io
