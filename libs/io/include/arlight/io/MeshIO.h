#pragma once
// Mesh files: Wavefront OBJ (+ MTL) and glTF 2.0 (.gltf with external or embedded buffers, .glb).
// glTF: the default scene's node tree with its transforms, every triangle primitive, POSITION, NORMAL,
// TEXCOORD_0, indices, base colour factor/texture, metallic/roughness factors/texture, emission (factor,
// texture, KHR_materials_emissive_strength; OBJ Ke, map_Ke); docs/gltf.md is the full table.
// Normals are computed (area-weighted) when a file has none. Non-finite positions, out-of-range
// indices, missing buffers and files with no triangle are errors naming the file.

#include <filesystem>
#include <string>
#include <vector>

#include "arlight/io/Mesh.h"

namespace arlight::io {

/// Reads .obj, .gltf or .glb; throws Error("<path>: <problem>"). The files a model refers to (glTF buffers
/// and images, OBJ material libraries and textures) must lie inside `root` - by default the model file's
/// folder - once links are followed; one outside is refused without being opened, and the error says
/// nothing about it but its name (docs/scene-format.md: model.root).
Mesh readMesh(const std::filesystem::path& path, const std::filesystem::path& root = {});

/// Whether the path names a glTF file (.gltf or .glb, any case): glTF is in metres, an OBJ has no unit.
bool isGltfFile(const std::filesystem::path& path);

/// Whether `file`, with its links followed, lies inside the folder `root`.
bool insideFolder(const std::filesystem::path& file, const std::filesystem::path& root);

/// Writes the mesh's positions, normals and triangles with one value in [0, 1] per vertex as a grey vertex
/// colour: .ply (binary little-endian; 8-bit sRGB-encoded colour plus the exact value as a float property
/// named `name`) or .obj (the common "v x y z r g b" extension, linear). Atomic; throws Error.
void writeMeshWithValues(const std::filesystem::path& path, const Mesh& mesh,
                         const std::vector<float>& values, const std::string& name);

}  // namespace arlight::io
