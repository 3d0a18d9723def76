#pragma once
// Mesh: triangles with per-vertex attributes and metallic-roughness materials, flattened into world
// space (node transforms applied). Units: metres; +Y up; counter-clockwise front faces.

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <memory>
#include <string>
#include <vector>

#include "arlight/core/Image.h"

namespace arlight::io {

/// A metallic-roughness material (glTF 2.0 core model).
struct Material {
    std::string name;
    glm::vec4 baseColor{1.0f};  ///< linear RGBA factor
    float metallic = 0.0f;      ///< 0 = dielectric, 1 = metal
    float roughness = 0.5f;     ///< perceptual roughness in [0, 1]; alpha = roughness^2
    std::shared_ptr<const ImageRGBA> baseColorTexture;          ///< linear (decoded from sRGB), or null
    std::shared_ptr<const ImageRGBA> metallicRoughnessTexture;  ///< linear; G = roughness, B = metallic
    /// Emitted radiance (glTF emissiveFactor times KHR_materials_emissive_strength; OBJ Ke), added after the
    /// lighting: an emission of 1 is as bright as a probe texel of 1. The texture multiplies it.
    glm::vec3 emissive{0.0f};
    std::shared_ptr<const ImageRGBA> emissiveTexture;  ///< linear (decoded from sRGB), or null
    /// Baked ambient occlusion (glTF occlusionTexture, R channel, linear), or null, and its strength: the
    /// occlusion used is 1 + strength (R - 1). The renderer takes the minimum of it and the dynamic AO, as
    /// both estimate the same quantity and a product would darken every crease twice.
    std::shared_ptr<const ImageRGBA> occlusionTexture;
    float occlusionStrength = 1.0f;
    /// Both sides drawn (a back face lit with the flipped normal); false: back faces culled (glTF's
    /// doubleSided, whose default is false; an OBJ says nothing and is drawn two-sided).
    bool doubleSided = true;
};

/// A run of indices drawn with one material.
struct Primitive {
    std::uint32_t firstIndex = 0;  ///< offset into Mesh::indices
    std::uint32_t indexCount = 0;  ///< multiple of 3
    int material = 0;              ///< index into Mesh::materials
};

/// Indexed triangle mesh with world-space attributes.
struct Mesh {
    std::vector<glm::vec3> positions;  ///< metres
    std::vector<glm::vec3> normals;    ///< unit length, same count as positions
    std::vector<glm::vec2> uvs;        ///< same count as positions (0 where the file has none)
    std::vector<std::uint32_t> indices;
    std::vector<Primitive> primitives;
    std::vector<Material> materials;  ///< at least one

    /// Number of triangles.
    std::size_t triangleCount() const { return indices.size() / 3; }
    /// Axis-aligned bounds; min > max for an empty mesh.
    void bounds(glm::vec3& min, glm::vec3& max) const;
};

/// Sets area-weighted vertex normals; vertices at the same position share one normal, so UV seams do not
/// show. Zero-area triangles contribute nothing; a vertex with no area gets +Y.
void computeNormals(Mesh& mesh);

}  // namespace arlight::io
