#pragma once
// Mesh: triangles with per-vertex attributes and metallic-roughness materials, flattened into world
// space (node transforms applied). Units: metres; +Y up; counter-clockwise front faces.

#include <cstdint>
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <memory>
#include <string>
#include <vector>

#include "arlight/core/Image.h"

namespace arlight::io {

/// How a texture repeats past [0, 1] (glTF sampler wrap modes).
enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };
/// How a texture is filtered (glTF sampler filters; minification also says whether mipmaps are used).
enum class Filter { Nearest, Linear };

/// A texture as a material uses it: the image, the texture-coordinate set it is read with, the
/// KHR_texture_transform applied to that set, and the sampler (glTF textureInfo).
struct TextureRef {
    std::shared_ptr<const ImageRGBA> image;  ///< linear RGBA, or null: no texture
    int texCoord = 0;                        ///< 0: Mesh::uvs, 1: Mesh::uvs1
    /// uv' = transform * (u, v, 1): KHR_texture_transform's translation * rotation * scale.
    glm::mat3 transform{1.0f};
    Wrap wrapS = Wrap::Repeat, wrapT = Wrap::Repeat;
    Filter magFilter = Filter::Linear, minFilter = Filter::Linear;
    bool mipmaps = true;  ///< minification between mip levels (glTF's *_MIPMAP_* filters; the default)

    explicit operator bool() const { return image != nullptr; }
    /// The coordinates the image is read at for a vertex's (u, v) of set texCoord.
    glm::vec2 apply(const glm::vec2& uv) const { return glm::vec2(transform * glm::vec3(uv, 1.0f)); }
    /// The nearest texel at (u, v) of its set (transform and wrap modes applied), for CPU estimates; the
    /// GPU filters. Requires an image.
    glm::vec4 nearest(const glm::vec2& uv) const;
};

/// How a material's alpha (base colour alpha times its texture's) is used (glTF alphaMode).
enum class AlphaMode {
    Opaque,  ///< alpha ignored
    Mask,    ///< a fragment with alpha below Material::alphaCutoff is not there (cut-outs: leaves, fences)
    Blend,   ///< the surface covers alpha of what lies behind it (glass, decals)
};

/// A metallic-roughness material (glTF 2.0 core model).
struct Material {
    std::string name;
    glm::vec4 baseColor{1.0f};  ///< linear RGBA factor
    float metallic = 0.0f;      ///< 0 = dielectric, 1 = metal
    float roughness = 0.5f;     ///< perceptual roughness in [0, 1]; alpha = roughness^2
    /// A dielectric's reflectance at normal incidence: 0.04 for glTF's default index of refraction 1.5
    /// (KHR_materials_ior and KHR_materials_specular's factor change it).
    float specularF0 = 0.04f;
    glm::vec3 specularColor{1.0f};        ///< KHR_materials_specular's specularColorFactor: tints specularF0
    TextureRef baseColorTexture;          ///< linear (decoded from sRGB); multiplies baseColor
    TextureRef metallicRoughnessTexture;  ///< linear; G = roughness, B = metallic
    /// Tangent-space normal map (glTF normalTexture: linear, +X right, +Y up in the image, +Z out) and its
    /// scale on X and Y. It needs Mesh::tangents (the file's TANGENT, or MikkTSpace: io/Tangents.h).
    TextureRef normalTexture;
    float normalScale = 1.0f;
    /// Emitted radiance (glTF emissiveFactor times KHR_materials_emissive_strength; OBJ Ke), added after the
    /// lighting: an emission of 1 is as bright as a probe texel of 1. The texture multiplies it.
    glm::vec3 emissive{0.0f};
    TextureRef emissiveTexture;  ///< linear (decoded from sRGB)
    /// Baked ambient occlusion (glTF occlusionTexture, R channel, linear), or null, and its strength: the
    /// occlusion used is 1 + strength (R - 1). The renderer takes the minimum of it and the dynamic AO, as
    /// both estimate the same quantity and a product would darken every crease twice.
    TextureRef occlusionTexture;
    float occlusionStrength = 1.0f;
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;  ///< for AlphaMode::Mask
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
    /// Optional attributes: empty, or one per position.
    std::vector<glm::vec4> tangents;  ///< xyz unit, orthogonal to the normal; w = +-1, bitangent = w n x t
    std::vector<glm::vec2> uvs1;      ///< the second texture-coordinate set (glTF TEXCOORD_1)
    std::vector<glm::vec4> colors;    ///< linear RGBA vertex colour multiplying the base colour (COLOR_0)
    /// Each vertex's index in its file's own vertex list (OBJ: its `v` lines, which the loader reorders and
    /// repeats per normal and uv; glTF: the primitives' vertices one after another), so that per-vertex
    /// results can be given back in the file's order. Empty for a mesh not read from a file.
    std::vector<std::uint32_t> sourceVertex;
    std::vector<std::uint32_t> indices;
    std::vector<Primitive> primitives;
    std::vector<Material> materials;  ///< at least one

    /// Number of triangles.
    std::size_t triangleCount() const { return indices.size() / 3; }
    /// Appends a copy of vertex v (every attribute the mesh has) and returns its index.
    std::uint32_t duplicateVertex(std::uint32_t v);
    /// Axis-aligned bounds; min > max for an empty mesh.
    void bounds(glm::vec3& min, glm::vec3& max) const;
};

/// How much of each triangle its material's alpha leaves (1 opaque): for MASK the share of 16 points
/// spread over the triangle whose alpha (base colour times texture times vertex colour) reaches the
/// cutoff, for BLEND their mean alpha. The ambient occlusion's emitters are weighted by it (ao::Surfels).
std::vector<float> triangleOpacity(const Mesh& mesh);

/// Sets area-weighted vertex normals; vertices at the same position share one normal, so UV seams do not
/// show. Zero-area triangles contribute nothing; a vertex with no area gets +Y.
void computeNormals(Mesh& mesh);

}  // namespace arlight::io
