#pragma once
// Uploads the renderer's parts share: textures from images, lat-long environments, mesh vertex arrays.

#include <span>

#include "arlight/core/Image.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/gpu/Gl.h"

namespace arlight::render {

/// A lat-long copy of any environment at a resolution that keeps its detail (the GPU reads lat-long).
envmap::EnvMap toLatLong(const envmap::EnvMap& e);

/// Uploads a lat-long environment as an RGBA32F texture (wrapping in u), reusing `tex` when the size matches.
void uploadEnvironment(const envmap::EnvMap& e, gpu::Texture& tex);

/// An RGBA16F texture of an image (row 0 first), repeating, with a mip chain if asked.
gpu::Texture uploadTexture2D(const ImageRGBA& img, bool mipmaps);

/// Interleaves (position, normal, uv) per vertex, as meshVertexArray reads them.
std::vector<float> interleaveVertices(std::span<const glm::vec3> positions,
                                      std::span<const glm::vec3> normals, std::span<const glm::vec2> uvs);

/// A vertex array over interleaved (position, normal, uv) vertices at binding 0, and attribute 3, the
/// per-vertex accessibility, at binding 1 (its buffer is bound later).
gpu::VertexArray meshVertexArray(GLuint vertices, GLuint indices);

}  // namespace arlight::render
