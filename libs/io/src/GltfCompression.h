#pragma once
// Compressed glTF geometry, decoded by arlight after tinygltf has read the file's buffers:
// KHR_draco_mesh_compression (Debian's libdraco) per primitive, EXT_meshopt_compression (Debian's
// libmeshoptimizer) per buffer view. Debian's tinygltf reads neither: it refuses a Draco primitive (its
// index accessor has no buffer view) and takes a meshopt file's fallback buffer (no uri, no data) for the
// GLB's binary chunk. The file is handed to it with those parts neutralised (prepareForTinyGltf), and the
// geometry comes from the decoders. Internal to io.

#include <tiny_gltf.h>

#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "arlight/io/Mesh.h"

namespace arlight::io {

/// One glTF primitive's vertex data before its node transform; an optional attribute is empty when the
/// primitive has none.
struct GltfPrimitiveData {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs, uvs1;
    std::vector<glm::vec4> colors, tangents;
    std::vector<std::uint32_t> indices;
    bool indexed = false;  ///< false: the vertices in order are the triangles
};

/// The bytes of buffer view `index`, checked to lie in their buffer (throws Error naming `path`).
std::span<const unsigned char> bufferViewBytes(const std::filesystem::path& path,
                                               const tinygltf::Model& model, int index);

/// Whether a primitive is compressed with KHR_draco_mesh_compression.
bool isDracoPrimitive(const tinygltf::Primitive& prim);

/// Decodes a Draco primitive's mesh: the attributes its extension names (POSITION, NORMAL, TEXCOORD_0/1,
/// COLOR_0, TANGENT) and its triangles. Throws Error naming `path` on a malformed stream.
GltfPrimitiveData decodeDracoPrimitive(const std::filesystem::path& path, const tinygltf::Model& model,
                                       const tinygltf::Primitive& prim);

/// A glTF (JSON) or GLB file's bytes as tinygltf can read them: the "indices" of Draco primitives removed,
/// meshopt fallback buffers given one byte of data; none when the file uses neither extension or is not
/// parseable (tinygltf then reads it as it is, and reports).
std::optional<std::vector<unsigned char>> prepareForTinyGltf(std::span<const unsigned char> file,
                                                             bool binary);

/// Refuses a GLB whose binary chunk claims more bytes than the file holds after its 8-byte chunk header:
/// tinygltf 2.7 compares the chunk's length without that header and reads up to 8 bytes past the file
/// (fuzz_glb). Other container errors are left to tinygltf's own messages.
void checkGlbChunks(const std::filesystem::path& path, std::span<const unsigned char> file);

/// The most bytes the meshopt buffer views of one file decode to (1 GiB): a few kilobytes of stream can
/// claim gigabytes.
inline constexpr std::size_t kMaxMeshoptBytes = std::size_t(1) << 30;

/// Decodes every EXT_meshopt_compression buffer view into a buffer of its own, so that accessors read
/// the decoded bytes. Throws Error naming `path` on a malformed stream.
void decodeMeshoptViews(const std::filesystem::path& path, tinygltf::Model& model);

}  // namespace arlight::io
