#include "arlight/io/MeshIO.h"

#include <tiny_gltf.h>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <map>
#include <sstream>
#include <tuple>

#include "GltfCompression.h"
#include "arlight/core/AtomicFile.h"
#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/io/ImageIO.h"
#include "arlight/io/Tangents.h"

namespace arlight::io {
namespace fs = std::filesystem;

namespace {

std::string lowerExtension(const fs::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}

std::string firstLine(std::string s) {
    s.erase(0, s.find_first_not_of(" \n\r\t"));
    const auto nl = s.find_first_of("\r\n");
    if (nl != std::string::npos) s.resize(nl);
    return s;
}

// Geometry that would draw as nothing or as one flat colour: coordinates whose squares overflow a float
// (areas, normals and the fit's scale are computed in float), a model of no size, or triangles that all lack
// an area.
void checkGeometry(const fs::path& path, const Mesh& mesh) {
    constexpr double MAX_COORDINATE = 1e18, MIN_EXTENT = 1e-9;
    glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::dvec3 p = mesh.positions[i];
        const double far = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
        if (far > MAX_COORDINATE) {
            char text[160];
            std::snprintf(text, sizeof text,
                          "vertex %zu lies %.3g from the origin; beyond %.0e float arithmetic overflows", i,
                          far, MAX_COORDINATE);
            fail(path.string(), text);
        }
        lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    const glm::dvec3 size = hi - lo;
    const double extent = std::max({size.x, size.y, size.z});
    if (!(extent >= MIN_EXTENT)) {
        char text[160];
        std::snprintf(text, sizeof text, "the model is %.3g across, smaller than %.0e: it has no shape",
                      extent, MIN_EXTENT);
        fail(path.string(), text);
    }
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const glm::dvec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                         c = mesh.positions[mesh.indices[t + 2]];
        if (glm::length(glm::cross(b - a, c - a)) > 1e-12 * extent * extent) return;
    }
    fail(path.string(), "all " + std::to_string(mesh.indices.size() / 3) +
                            " triangles are degenerate (no area): nothing to draw");
}

// The optional attributes as Mesh documents them (a file can hold anything): a tangent of unit length
// with w = +-1, one that is not finite, zero or along its normal replaced by a direction orthogonal to the
// normal (the file's own otherwise, not re-orthogonalised: the shader does that per pixel, and MikkTSpace
// leaves triangles without texture area at (1, 0, 0)); colours finite and non-negative; a second uv set
// finite.
void sanitizeOptionalAttributes(Mesh& mesh) {
    const auto finite = [](const auto& v) {
        for (int c = 0; c < v.length(); ++c)
            if (!std::isfinite(v[c])) return false;
        return true;
    };
    for (std::size_t i = 0; i < mesh.tangents.size(); ++i) {
        glm::vec4& t = mesh.tangents[i];
        const glm::vec3 n = mesh.normals[i];
        glm::vec3 d = finite(t) ? glm::vec3(t) : glm::vec3(0.0f);
        if (!(glm::length(d - glm::dot(d, n) * n) > 1e-6f * glm::length(d)) || !(glm::length(d) > 0.0f))
            d = glm::cross(n, std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
        t = glm::vec4(glm::normalize(d), t.w < 0.0f ? -1.0f : 1.0f);
    }
    for (glm::vec4& c : mesh.colors)
        for (int k = 0; k < 4; ++k) c[k] = std::isfinite(c[k]) ? std::clamp(c[k], 0.0f, MAX_TEXEL) : 1.0f;
    for (glm::vec2& uv : mesh.uvs1)
        if (!finite(uv)) uv = glm::vec2(0.0f);
}

// Checks what every reader must guarantee before a mesh leaves io.
void validate(const fs::path& path, Mesh& mesh) {
    if (mesh.indices.empty()) fail(path.string(), "the mesh has no triangles");
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3& p = mesh.positions[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            fail(path.string(), "vertex " + std::to_string(i) + " has a non-finite position (NaN or Inf)");
    }
    for (std::uint32_t idx : mesh.indices)
        if (idx >= mesh.positions.size())
            fail(path.string(), "a triangle refers to a vertex that does not exist");
    checkGeometry(path, mesh);
    if (mesh.materials.empty()) mesh.materials.push_back(Material{});
    if (mesh.uvs.size() != mesh.positions.size()) mesh.uvs.assign(mesh.positions.size(), glm::vec2(0.0f));
    bool normalsOk = mesh.normals.size() == mesh.positions.size();
    for (std::size_t i = 0; normalsOk && i < mesh.normals.size(); ++i) {
        const float len = glm::length(mesh.normals[i]);
        normalsOk = std::isfinite(len) && len > 1e-8f;
    }
    if (!normalsOk) {
        computeNormals(mesh);
    } else {
        for (auto& n : mesh.normals) n = glm::normalize(n);
    }
    sanitizeOptionalAttributes(mesh);
}

std::shared_ptr<const ImageRGBA> loadTextureFile(const fs::path& file) {
    return std::make_shared<const ImageRGBA>(readImage(file));
}

// Refuses a file a model refers to outside its root (named as the model wrote it).
void requireInside(const fs::path& model, const fs::path& file, const std::string& written,
                   const fs::path& root) {
    if (!insideFolder(file, root))
        fail(model.string(), "refers to '" + written + "', outside the model's folder " + root.string() +
                                 " (set model.root to allow a wider one)");
}

// ---- OBJ ----

// tinyobjloader reads "nan" as 0 without complaint: look for non-finite vertex values first; and the
// material libraries it would open must lie inside the root.
void prescanObj(const fs::path& path, const fs::path& root) {
    std::ifstream in(path);
    std::string line;
    std::size_t lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        if (line.rfind("mtllib", 0) == 0) {
            std::istringstream words(line.substr(6));
            for (std::string lib; words >> lib;) requireInside(path, path.parent_path() / lib, lib, root);
            continue;
        }
        if (line.rfind("v ", 0) != 0) continue;
        std::string lowered = line;
        std::transform(lowered.begin(), lowered.end(), lowered.begin(),
                       [](unsigned char c) { return std::tolower(c); });
        if (lowered.find("nan") != std::string::npos || lowered.find("inf") != std::string::npos)
            fail(path.string(),
                 "line " + std::to_string(lineNo) + ": vertex position is not finite (NaN or Inf)");
    }
}

// An MTL material: Kd and its texture, d, Pr, Pm, Ke and its texture.
Material objMaterial(const fs::path& path, const tinyobj::material_t& m, const fs::path& dir,
                     const fs::path& root) {
    Material mat;
    mat.name = m.name;
    mat.baseColor = glm::vec4(m.diffuse[0], m.diffuse[1], m.diffuse[2], m.dissolve);
    mat.roughness = m.roughness > 0.0f ? m.roughness : 0.5f;
    mat.metallic = m.metallic;
    if (m.dissolve < 1.0f) mat.alphaMode = AlphaMode::Blend;  // d (dissolve) below 1: see-through
    const auto texture = [&](const std::string& name) {
        TextureRef ref;
        if (name.empty()) return ref;
        requireInside(path, dir / name, name, root);
        ref.image = loadTextureFile(dir / name);
        return ref;
    };
    mat.baseColorTexture = texture(m.diffuse_texname);
    mat.normalTexture = texture(m.normal_texname);  // `norm`: a tangent-space normal map
    for (int c = 0; c < 3; ++c)
        mat.emissive[c] = std::isfinite(m.emission[c]) ? std::clamp(m.emission[c], 0.0f, MAX_TEXEL) : 0.0f;
    mat.emissiveTexture = texture(m.emissive_texname);
    return mat;
}

Mesh readObj(const fs::path& path, const fs::path& root) {
    prescanObj(path, root);
    tinyobj::ObjReader reader;
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    if (!reader.ParseFromFile(path.string(), config))
        fail(path.string(), "cannot read OBJ: " + firstLine(reader.Error()));
    if (!reader.Warning().empty()) log::debug(path.string() + ": " + firstLine(reader.Warning()));

    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    Mesh mesh;
    const fs::path dir = path.parent_path();
    for (const tinyobj::material_t& m : reader.GetMaterials())
        mesh.materials.push_back(objMaterial(path, m, dir, root));
    if (mesh.materials.empty()) mesh.materials.push_back(Material{});

    // One vertex per distinct (position, normal, uv) triple; triangles grouped by material.
    const bool hasNormals = !attrib.normals.empty();
    std::map<std::tuple<int, int, int>, std::uint32_t> vertexOf;
    std::map<int, std::vector<std::uint32_t>> byMaterial;
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        const auto& idx = shape.mesh.indices;
        for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
            const int mat = std::clamp(shape.mesh.material_ids.empty() ? 0 : shape.mesh.material_ids[f], 0,
                                       static_cast<int>(mesh.materials.size()) - 1);
            for (int k = 0; k < 3; ++k) {
                const tinyobj::index_t& ix = idx[3 * f + static_cast<std::size_t>(k)];
                if (ix.vertex_index < 0 || 3 * std::size_t(ix.vertex_index) + 2 >= attrib.vertices.size())
                    fail(path.string(), "a face refers to a vertex that does not exist");
                const int ni = hasNormals ? ix.normal_index : -1;
                auto key = std::make_tuple(ix.vertex_index, ni, ix.texcoord_index);
                auto [it, inserted] =
                    vertexOf.emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
                if (inserted) {
                    const float* v = &attrib.vertices[3 * static_cast<std::size_t>(ix.vertex_index)];
                    mesh.positions.emplace_back(v[0], v[1], v[2]);
                    mesh.sourceVertex.push_back(static_cast<std::uint32_t>(ix.vertex_index));
                    if (ni >= 0 && 3 * std::size_t(ni) + 2 < attrib.normals.size()) {
                        const float* n = &attrib.normals[3 * static_cast<std::size_t>(ni)];
                        mesh.normals.emplace_back(n[0], n[1], n[2]);
                    } else {
                        mesh.normals.emplace_back(0.0f);
                    }
                    if (ix.texcoord_index >= 0 &&
                        2 * std::size_t(ix.texcoord_index) + 1 < attrib.texcoords.size()) {
                        const float* t = &attrib.texcoords[2 * static_cast<std::size_t>(ix.texcoord_index)];
                        mesh.uvs.emplace_back(t[0], 1.0f - t[1]);  // OBJ v goes up; images go down
                    } else {
                        mesh.uvs.emplace_back(0.0f);
                    }
                }
                byMaterial[mat].push_back(it->second);
            }
        }
    }
    for (auto& [mat, tris] : byMaterial) {
        Primitive prim{static_cast<std::uint32_t>(mesh.indices.size()),
                       static_cast<std::uint32_t>(tris.size()), mat};
        mesh.indices.insert(mesh.indices.end(), tris.begin(), tris.end());
        mesh.primitives.push_back(prim);
    }
    if (!hasNormals) mesh.normals.clear();
    return mesh;
}

// ---- glTF ----

struct AccessorView {
    const unsigned char* data = nullptr;
    std::size_t count = 0, stride = 0;
    int componentType = 0, components = 0;
    bool normalized = false;
};

// The accessor `accessorIndex`, used as `use` (POSITION, NORMAL, ...) with `components` per element (3 for
// VEC3, 1 for SCALAR): a reader reads that many, so an accessor with fewer would be read past its bytes.
AccessorView viewOf(const fs::path& path, const tinygltf::Model& model, int accessorIndex, const char* use,
                    int components) {
    if (accessorIndex < 0 || accessorIndex >= static_cast<int>(model.accessors.size()))
        fail(path.string(), "glTF accessor " + std::to_string(accessorIndex) + " does not exist");
    const tinygltf::Accessor& acc = model.accessors[static_cast<std::size_t>(accessorIndex)];
    if (acc.sparse.isSparse) fail(path.string(), "sparse glTF accessors are not supported");
    if (acc.bufferView < 0 || acc.bufferView >= static_cast<int>(model.bufferViews.size()))
        fail(path.string(), "glTF accessor " + std::to_string(accessorIndex) + " has no buffer view");
    const std::span<const unsigned char> view = bufferViewBytes(path, model, acc.bufferView);
    const tinygltf::BufferView& bv = model.bufferViews[static_cast<std::size_t>(acc.bufferView)];
    AccessorView v;
    v.componentType = acc.componentType;
    v.components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(acc.type));
    v.normalized = acc.normalized;
    v.count = acc.count;
    const int compSize = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(acc.componentType));
    if (v.components <= 0 || compSize <= 0) fail(path.string(), "glTF accessor has an unknown type");
    if (v.components != components)
        fail(path.string(), "glTF accessor " + std::to_string(accessorIndex) + " (" + use + ") has " +
                                std::to_string(v.components) + " components, not " +
                                std::to_string(components));
    const std::size_t elemSize = static_cast<std::size_t>(compSize * v.components);
    v.stride = bv.byteStride ? bv.byteStride : elemSize;
    // The accessor's bytes must lie in its view (bufferViewBytes checked the view against its buffer);
    // every sum and product is checked before it is formed, so a huge count or offset cannot wrap around.
    const auto past = [&] {
        fail(path.string(),
             "glTF accessor " + std::to_string(accessorIndex) + " reads past the end of its buffer");
    };
    if (acc.byteOffset > view.size()) past();
    const std::size_t available = view.size() - acc.byteOffset;
    if (v.count > 0 && (elemSize > available || (v.count - 1) > (available - elemSize) / v.stride)) past();
    v.data = view.data() + acc.byteOffset;
    return v;
}

float componentAsFloat(const AccessorView& v, std::size_t i, int c) {
    const unsigned char* p = v.data + i * v.stride;
    switch (v.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p + 4 * c, 4);
            return f;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return p[c] / (v.normalized ? 255.0f : 1.0f);
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const float f = static_cast<float>(static_cast<signed char>(p[c]));
            return v.normalized ? std::max(f / 127.0f, -1.0f) : f;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t s;
            std::memcpy(&s, p + 2 * c, 2);
            return s / (v.normalized ? 65535.0f : 1.0f);
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t s;
            std::memcpy(&s, p + 2 * c, 2);
            return v.normalized ? std::max(s / 32767.0f, -1.0f) : static_cast<float>(s);
        }
        default:
            return 0.0f;
    }
}

std::uint32_t indexAt(const AccessorView& v, std::size_t i) {
    const unsigned char* p = v.data + i * v.stride;
    switch (v.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t s;
            std::memcpy(&s, p, 2);
            return s;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t s;
            std::memcpy(&s, p, 4);
            return s;
        }
        default:
            return 0;
    }
}

glm::mat4 nodeMatrix(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) {
        glm::dmat4 m;
        std::memcpy(glm::value_ptr(m), node.matrix.data(), sizeof(double) * 16);  // column-major, as glTF
        return glm::mat4(m);
    }
    glm::dmat4 t(1.0), r(1.0), s(1.0);
    if (node.translation.size() == 3)
        t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1.0);
    if (node.rotation.size() == 4)
        r = glm::mat4_cast(
            glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
    if (node.scale.size() == 3)
        s = glm::scale(glm::dmat4(1.0), glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    return glm::mat4(t * r * s);
}

// Decodes a glTF image (already loaded by tinygltf) to linear RGBA; sRGB for colour, linear for data.
std::shared_ptr<const ImageRGBA> gltfImage(const fs::path& path, const tinygltf::Model& model,
                                           int textureIndex, bool srgb) {
    if (textureIndex >= static_cast<int>(model.textures.size()))
        fail(path.string(), "glTF texture index out of range");
    const int source = model.textures[static_cast<std::size_t>(textureIndex)].source;
    if (source < 0 || source >= static_cast<int>(model.images.size()))
        fail(path.string(), "glTF texture has no image");
    const tinygltf::Image& im = model.images[static_cast<std::size_t>(source)];
    if (im.width <= 0 || im.height <= 0 || im.image.empty())
        fail(path.string(), "glTF image '" + im.uri + "' could not be loaded");
    auto img = std::make_shared<ImageRGBA>(im.width, im.height, glm::vec4(0, 0, 0, 1));
    const int comps = im.component;
    const bool sixteen = im.bits == 16;
    for (std::size_t i = 0; i < img->size(); ++i) {
        glm::vec4 px(0, 0, 0, 1);
        for (int c = 0; c < std::min(comps, 4); ++c) {
            float v;
            if (sixteen) {
                std::uint16_t s;
                std::memcpy(
                    &s, &im.image[2 * (i * static_cast<std::size_t>(comps) + static_cast<std::size_t>(c))],
                    2);
                v = s / 65535.0f;
            } else {
                v = im.image[i * static_cast<std::size_t>(comps) + static_cast<std::size_t>(c)] / 255.0f;
            }
            px[c] = (srgb && c < 3) ? srgbToLinear(v) : v;
        }
        if (comps < 3) px.g = px.b = px.r;
        img->data()[i] = px;
    }
    return img;
}

// A glTF sampler's wrap mode and filters.
void applySampler(const fs::path& path, const tinygltf::Model& model, int samplerIndex, TextureRef& ref) {
    if (samplerIndex < 0) return;  // no sampler: repeat, and filters of the reader's choice
    if (samplerIndex >= static_cast<int>(model.samplers.size()))
        fail(path.string(), "glTF texture refers to a missing sampler");
    const tinygltf::Sampler& s = model.samplers[static_cast<std::size_t>(samplerIndex)];
    const auto wrap = [](int mode) {
        return mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? Wrap::ClampToEdge
               : mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? Wrap::MirroredRepeat
                                                               : Wrap::Repeat;
    };
    ref.wrapS = wrap(s.wrapS), ref.wrapT = wrap(s.wrapT);
    if (s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST) ref.magFilter = Filter::Nearest;
    switch (s.minFilter) {
        case TINYGLTF_TEXTURE_FILTER_NEAREST:
            ref.minFilter = Filter::Nearest, ref.mipmaps = false;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR:
            ref.mipmaps = false;
            break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
            ref.minFilter = Filter::Nearest;
            break;
        default:  // LINEAR_MIPMAP_* or none given: trilinear
            break;
    }
}

// KHR_texture_transform: uv' = translation * rotation * scale * uv, and the set it may override.
void applyTextureTransform(const fs::path& path, const tinygltf::ExtensionMap& extensions, TextureRef& ref) {
    const auto it = extensions.find("KHR_texture_transform");
    if (it == extensions.end()) return;
    const tinygltf::Value& t = it->second;
    const auto number = [&](const tinygltf::Value& v, double fallback) {
        if (!v.IsNumber()) return fallback;
        const double x = v.GetNumberAsDouble();
        if (!std::isfinite(x) || std::abs(x) > 1e6)
            fail(path.string(), "KHR_texture_transform holds a value that is not a finite number below 1e6");
        return x;
    };
    const auto pair = [&](const char* key, double fallback) {
        if (!t.Has(key) || !t.Get(key).IsArray() || t.Get(key).ArrayLen() != 2)
            return glm::vec2(static_cast<float>(fallback));
        return glm::vec2(static_cast<float>(number(t.Get(key).Get(0), fallback)),
                         static_cast<float>(number(t.Get(key).Get(1), fallback)));
    };
    const glm::vec2 offset = pair("offset", 0.0), scale = pair("scale", 1.0);
    const float rotation = t.Has("rotation") ? static_cast<float>(number(t.Get("rotation"), 0.0)) : 0.0f;
    const float c = std::cos(rotation), sn = std::sin(rotation);
    // Columns: the spec's row-major [[c, s, 0], [-s, c, 0], [0, 0, 1]] and the offset in the third column.
    const glm::mat3 translate(glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(offset, 1));
    const glm::mat3 rotate(glm::vec3(c, -sn, 0), glm::vec3(sn, c, 0), glm::vec3(0, 0, 1));
    const glm::mat3 scaling(glm::vec3(scale.x, 0, 0), glm::vec3(0, scale.y, 0), glm::vec3(0, 0, 1));
    ref.transform = translate * rotate * scaling;
    if (t.Has("texCoord") && t.Get("texCoord").IsNumber()) ref.texCoord = t.Get("texCoord").GetNumberAsInt();
}

// A glTF textureInfo (index, texCoord, extensions): the image, its set, transform and sampler.
TextureRef gltfTexture(const fs::path& path, const tinygltf::Model& model, int index, int texCoord,
                       const tinygltf::ExtensionMap& extensions, bool srgb) {
    TextureRef ref;
    if (index < 0) return ref;
    ref.image = gltfImage(path, model, index, srgb);
    ref.texCoord = texCoord;
    applySampler(path, model, model.textures[static_cast<std::size_t>(index)].sampler, ref);
    applyTextureTransform(path, extensions, ref);
    if (ref.texCoord != 0 && ref.texCoord != 1)
        fail(path.string(), "a texture reads TEXCOORD_" + std::to_string(ref.texCoord) +
                                "; arlight reads TEXCOORD_0 and TEXCOORD_1");
    return ref;
}
template <class Info>
TextureRef gltfTexture(const fs::path& path, const tinygltf::Model& model, const Info& info, bool srgb) {
    return gltfTexture(path, model, info.index, info.texCoord, info.extensions, srgb);
}

// KHR_materials_ior and KHR_materials_specular's factors: the dielectric's reflectance at normal incidence,
// ((ior - 1) / (ior + 1))^2 times specularFactor, tinted by specularColorFactor (docs/gltf.md: the
// specular textures are not read).
void gltfSpecular(const fs::path& path, const tinygltf::Material& m, Material& mat) {
    const auto number = [&](const char* ext, const char* key, double lo, double hi, double fallback) {
        const auto it = m.extensions.find(ext);
        if (it == m.extensions.end() || !it->second.Has(key)) return fallback;
        const double x = it->second.Get(key).GetNumberAsDouble();
        if (!(x >= lo && x <= hi))
            fail(path.string(), std::string("glTF ") + ext + " " + key + " must be a number in [" +
                                    std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return x;
    };
    const double ior = number("KHR_materials_ior", "ior", 1.0, 10.0, 1.5);
    const double factor = number("KHR_materials_specular", "specularFactor", 0.0, 1.0, 1.0);
    const double f0 = (ior - 1.0) / (ior + 1.0);
    mat.specularF0 = static_cast<float>(f0 * f0 * factor);
    const auto specular = m.extensions.find("KHR_materials_specular");
    if (specular != m.extensions.end() && specular->second.Has("specularColorFactor")) {
        const tinygltf::Value& c = specular->second.Get("specularColorFactor");
        if (!c.IsArray() || c.ArrayLen() != 3)
            fail(path.string(), "glTF KHR_materials_specular specularColorFactor must be 3 numbers");
        for (int k = 0; k < 3; ++k) {
            const double x = c.Get(k).GetNumberAsDouble();
            if (!(x >= 0.0 && x <= 1e3))
                fail(path.string(),
                     "glTF KHR_materials_specular specularColorFactor must be numbers in [0, 1000]");
            mat.specularColor[k] = static_cast<float>(x);
        }
    }
}

// A glTF metallic-roughness material with its textures.
Material gltfMaterial(const fs::path& path, const tinygltf::Model& model, const tinygltf::Material& m) {
    Material mat;
    mat.name = m.name;
    const auto& pbr = m.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4)
        mat.baseColor = glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2],
                                  pbr.baseColorFactor[3]);
    mat.metallic = static_cast<float>(pbr.metallicFactor);
    mat.roughness = static_cast<float>(pbr.roughnessFactor);
    mat.baseColorTexture = gltfTexture(path, model, pbr.baseColorTexture, true);
    mat.metallicRoughnessTexture = gltfTexture(path, model, pbr.metallicRoughnessTexture, false);
    mat.normalTexture = gltfTexture(path, model, m.normalTexture, false);
    mat.normalScale = static_cast<float>(std::clamp(m.normalTexture.scale, -1e3, 1e3));
    if (m.emissiveFactor.size() == 3) {
        // (Finite and non-negative: a factor is a radiance; JSON can say anything.)
        for (int c = 0; c < 3; ++c)
            mat.emissive[c] = static_cast<float>(std::clamp(m.emissiveFactor[static_cast<std::size_t>(c)],
                                                            0.0, static_cast<double>(MAX_TEXEL)));
    }
    const auto strength = m.extensions.find("KHR_materials_emissive_strength");
    if (strength != m.extensions.end() && strength->second.Has("emissiveStrength")) {
        const double k = strength->second.Get("emissiveStrength").GetNumberAsDouble();
        if (!(k >= 0.0 && k <= 1e9))
            fail(path.string(), "glTF emissiveStrength must be a number in [0, 1e9]");
        mat.emissive *= static_cast<float>(k);
    }
    mat.emissiveTexture = gltfTexture(path, model, m.emissiveTexture, true);
    mat.occlusionTexture = gltfTexture(path, model, m.occlusionTexture, false);
    mat.occlusionStrength = static_cast<float>(std::clamp(m.occlusionTexture.strength, 0.0, 1.0));
    mat.doubleSided = m.doubleSided;
    if (m.alphaMode == "MASK") mat.alphaMode = AlphaMode::Mask;
    if (m.alphaMode == "BLEND") mat.alphaMode = AlphaMode::Blend;
    mat.alphaCutoff = static_cast<float>(std::clamp(m.alphaCutoff, 0.0, 1.0));
    gltfSpecular(path, m, mat);
    return mat;
}

// A primitive's optional attribute from its accessor (empty when it has none); `components` lists the
// element sizes it may have (COLOR_0: 3 or 4), `read(view, i)` converts one element.
template <class T, class Read>
std::vector<T> readAttribute(const fs::path& path, const tinygltf::Model& model,
                             const tinygltf::Primitive& prim, const char* name,
                             std::initializer_list<int> components, std::size_t count, Read read) {
    std::vector<T> out;
    const auto it = prim.attributes.find(name);
    if (it == prim.attributes.end()) return out;
    int n = *components.begin();
    if (it->second >= 0 && it->second < static_cast<int>(model.accessors.size())) {
        const int type = model.accessors[static_cast<std::size_t>(it->second)].type;
        const int have = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(type));
        if (std::find(components.begin(), components.end(), have) != components.end()) n = have;
    }
    const AccessorView v = viewOf(path, model, it->second, name, n);
    if (v.count != count)
        fail(path.string(), std::string("glTF ") + name + " count differs from POSITION count");
    out.reserve(v.count);
    for (std::size_t i = 0; i < v.count; ++i) out.push_back(read(v, i));
    return out;
}

// A primitive's vertex data from its accessors.
GltfPrimitiveData readAccessors(const fs::path& path, const tinygltf::Model& model,
                                const tinygltf::Primitive& prim) {
    GltfPrimitiveData d;
    auto posIt = prim.attributes.find("POSITION");
    if (posIt == prim.attributes.end()) fail(path.string(), "glTF primitive has no POSITION");
    const AccessorView pos = viewOf(path, model, posIt->second, "POSITION", 3);
    const auto vec3At = [](const AccessorView& v, std::size_t i) {
        return glm::vec3(componentAsFloat(v, i, 0), componentAsFloat(v, i, 1), componentAsFloat(v, i, 2));
    };
    const auto uvAt = [](const AccessorView& v, std::size_t i) {
        return glm::vec2(componentAsFloat(v, i, 0), componentAsFloat(v, i, 1));
    };
    const auto vec4At = [](const AccessorView& v, std::size_t i) {
        return glm::vec4(componentAsFloat(v, i, 0), componentAsFloat(v, i, 1), componentAsFloat(v, i, 2),
                         v.components == 4 ? componentAsFloat(v, i, 3) : 1.0f);
    };
    for (std::size_t i = 0; i < pos.count; ++i) d.positions.push_back(vec3At(pos, i));
    d.normals = readAttribute<glm::vec3>(path, model, prim, "NORMAL", {3}, pos.count, vec3At);
    d.uvs = readAttribute<glm::vec2>(path, model, prim, "TEXCOORD_0", {2}, pos.count, uvAt);
    d.uvs1 = readAttribute<glm::vec2>(path, model, prim, "TEXCOORD_1", {2}, pos.count, uvAt);
    d.colors = readAttribute<glm::vec4>(path, model, prim, "COLOR_0", {4, 3}, pos.count, vec4At);
    d.tangents = readAttribute<glm::vec4>(path, model, prim, "TANGENT", {4}, pos.count, vec4At);
    d.indexed = prim.indices >= 0;
    if (d.indexed) {
        const AccessorView iv = viewOf(path, model, prim.indices, "indices", 1);
        d.indices.reserve(iv.count);
        for (std::size_t i = 0; i < iv.count; ++i) d.indices.push_back(indexAt(iv, i));
    }
    return d;
}

// Appends an optional attribute of `count` vertices after `base` (other primitives may have left `out`
// empty): padded with `fallback` where earlier primitives had none, and where this one has none but
// others had. The first primitive's values are moved, not copied (a large single-primitive file is not held
// twice).
template <class T>
void appendOptional(std::vector<T>& out, std::vector<T>& values, std::size_t base, std::size_t count,
                    const T& fallback) {
    if (values.empty()) {
        if (!out.empty()) out.resize(base + count, fallback);
        return;
    }
    if (base == 0 && out.empty()) {
        out = std::move(values);
        return;
    }
    out.resize(base, fallback);
    out.insert(out.end(), values.begin(), values.end());
    values = {};
}

// Appends one triangle primitive (from its accessors, or decoded from Draco) under the node transform
// `world`; `allHaveNormals` turns false when it has none, and `needsTangents` lists it when its material has
// a normal map and the file gives no TANGENT.
void appendPrimitive(const fs::path& path, const tinygltf::Model& model, const tinygltf::Primitive& prim,
                     const glm::mat4& world, int defaultMaterial, Mesh& mesh, bool& allHaveNormals,
                     std::vector<std::size_t>& needsTangents) {
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) {
        log::warn(path.string() + ": skipping a primitive that is not made of triangles");
        return;
    }
    GltfPrimitiveData d =
        isDracoPrimitive(prim) ? decodeDracoPrimitive(path, model, prim) : readAccessors(path, model, prim);
    const std::size_t base = mesh.positions.size(), count = d.positions.size();
    const glm::mat3 linear(world), normalMatrix = glm::inverseTranspose(linear);
    const bool mirrored = glm::determinant(linear) < 0.0f;
    for (glm::vec3& p : d.positions) p = glm::vec3(world * glm::vec4(p, 1.0f));
    for (glm::vec3& n : d.normals) n = normalMatrix * n;
    // Tangents follow the surface (the model matrix, not the normal matrix); a mirror flips the bitangent.
    for (glm::vec4& t : d.tangents)
        t = glm::vec4(linear * glm::vec3(t), (t.w < 0.0f) != mirrored ? -1.0f : 1.0f);
    if (d.normals.empty()) allHaveNormals = false;
    appendOptional(mesh.positions, d.positions, base, count, glm::vec3(0.0f));
    appendOptional(mesh.normals, d.normals, base, count, glm::vec3(0.0f));
    mesh.normals.resize(mesh.positions.size(), glm::vec3(0.0f));
    appendOptional(mesh.uvs, d.uvs, base, count, glm::vec2(0.0f));
    mesh.uvs.resize(mesh.positions.size(), glm::vec2(0.0f));
    appendOptional(mesh.uvs1, d.uvs1, base, count, glm::vec2(0.0f));
    appendOptional(mesh.colors, d.colors, base, count, glm::vec4(1.0f));
    const bool fileTangents = !d.tangents.empty();
    appendOptional(mesh.tangents, d.tangents, base, count, glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    const int materialIndex =
        prim.material >= 0 && prim.material < defaultMaterial ? prim.material : defaultMaterial;
    const bool generate =
        !fileTangents && mesh.materials[static_cast<std::size_t>(materialIndex)].normalTexture;
    Primitive out;
    out.firstIndex = static_cast<std::uint32_t>(mesh.indices.size());
    out.material = materialIndex;
    if (!d.indexed) {
        d.indices.resize(count);
        for (std::size_t i = 0; i < count; ++i) d.indices[i] = static_cast<std::uint32_t>(i);
    }
    for (std::uint32_t& idx : d.indices) {
        if (idx >= count) fail(path.string(), "glTF index out of range of its primitive");
        idx += static_cast<std::uint32_t>(base);
    }
    if (mesh.indices.empty())
        mesh.indices = std::move(d.indices);
    else
        mesh.indices.insert(mesh.indices.end(), d.indices.begin(), d.indices.end());
    // A mirroring transform flips the winding; keep faces counter-clockwise.
    const std::size_t added = mesh.indices.size() - out.firstIndex;
    mesh.indices.resize(out.firstIndex + added / 3 * 3);
    if (mirrored)
        for (std::size_t t = out.firstIndex; t < mesh.indices.size(); t += 3)
            std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
    out.indexCount = static_cast<std::uint32_t>(mesh.indices.size() - out.firstIndex);
    if (out.indexCount == 0) return;
    if (generate) needsTangents.push_back(mesh.primitives.size());
    mesh.primitives.push_back(out);
}

// tinygltf's file access, kept inside the root: a file outside is refused before it is opened.
struct GltfFiles {
    fs::path root;
    std::string base;     // the model's folder as tinygltf joins it to a URI
    std::string refused;  // the first path refused
};

tinygltf::FsCallbacks gltfFiles(GltfFiles& files) {
    tinygltf::FsCallbacks fsc;
    fsc.FileExists = [](const std::string& file, void* user) {
        auto& f = *static_cast<GltfFiles*>(user);
        // A URI that leads out of the model's folder is "found", so that ReadWholeFile refuses it by name;
        // tinygltf's second guess, the working directory, is not searched.
        if (!insideFolder(file, f.root)) return file.rfind(f.base, 0) == 0 && !f.base.empty();
        return tinygltf::FileExists(file, nullptr);
    };
    fsc.ExpandFilePath = [](const std::string& file, void*) { return file; };
    fsc.ReadWholeFile = [](std::vector<unsigned char>* out, std::string* err, const std::string& file,
                           void* user) {
        auto& f = *static_cast<GltfFiles*>(user);
        if (!insideFolder(file, f.root)) {
            if (f.refused.empty()) f.refused = file;
            if (err) *err = "outside the model's folder";
            return false;
        }
        std::error_code ec;
        if (fs::is_directory(file, ec)) {
            if (err) *err = "is a folder";
            return false;
        }
        return tinygltf::ReadWholeFile(out, err, file, nullptr);
    };
    fsc.WriteWholeFile = nullptr;
    fsc.user_data = &files;
    return fsc;
}

// tinygltf decodes images with stb: the same header checks as readImage first (a Radiance run of 0 would
// hang it, a tiny PNG could claim 4 GB). An image in a buffer view gets that view's bytes without tinygltf
// checking that they lie in the buffer (fuzz_glb): this checks, before reading them.
struct ImageCheck {
    std::string error;
    const tinygltf::Model* model;
};
bool checkedImageLoader(tinygltf::Image* image, const int index, std::string* err, std::string* warn, int w,
                        int h, const unsigned char* bytes, int size, void* user) {
    auto& check = *static_cast<ImageCheck*>(user);
    try {
        const std::string name = "image " + std::to_string(index);
        if (image->bufferView >= 0) {
            const tinygltf::BufferView& bv =
                check.model->bufferViews.at(static_cast<std::size_t>(image->bufferView));
            const std::size_t buffer =
                check.model->buffers.at(static_cast<std::size_t>(bv.buffer)).data.size();
            if (bv.byteOffset > buffer || bv.byteLength > buffer - bv.byteOffset)
                throw Error(name + ": its buffer view reads past the end of its buffer");
        }
        checkImageBytes(name, std::vector<unsigned char>(bytes, bytes + size));
    } catch (const std::exception& e) {
        check.error = e.what();
        if (err) *err += e.what();
        return false;
    }
    return tinygltf::LoadImageData(image, index, err, warn, w, h, bytes, size, nullptr);
}

// The file read by tinygltf, with its files kept inside the root, its images checked, the extensions it
// requires checked against what arlight reads, and its meshopt views decoded.
void loadGltfModel(const fs::path& path, bool binary, const fs::path& root, tinygltf::Model& model) {
    tinygltf::TinyGLTF loader;
    GltfFiles files{root, path.parent_path().string(), {}};
    loader.SetFsCallbacks(gltfFiles(files));
    ImageCheck imageCheck{{}, &model};
    loader.SetImageLoader(checkedImageLoader, &imageCheck);
    std::string err, warn;
    bool ok = false;
    {
        // A Draco or meshopt file goes to tinygltf with what it cannot read neutralised (GltfCompression.h).
        const std::vector<unsigned char> bytes = readFileBytes(path);
        if (binary) checkGlbChunks(path, bytes);
        const std::optional<std::vector<unsigned char>> prepared = prepareForTinyGltf(bytes, binary);
        const std::vector<unsigned char>& file = prepared ? *prepared : bytes;
        const std::string dir = path.parent_path().string();
        try {
            ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, file.data(),
                                                      static_cast<unsigned>(file.size()), dir)
                        : loader.LoadASCIIFromString(&model, &err, &warn,
                                                     reinterpret_cast<const char*>(file.data()),
                                                     static_cast<unsigned>(file.size()), dir);
        } catch (const std::exception& e) {
            // tinygltf lets some malformed files throw (a GLB buffer of length 0: std::out_of_range;
            // fuzz_glb).
            fail(path.string(), std::string("cannot read glTF: the file is malformed (") + e.what() + ")");
        }
    }
    if (!imageCheck.error.empty()) fail(path.string(), "glTF " + imageCheck.error);
    if (!files.refused.empty()) {
        const fs::path refused = fs::path(files.refused).lexically_relative(path.parent_path());
        requireInside(path, files.refused, refused.empty() ? files.refused : refused.string(), root);
    }
    // A required extension arlight does not read is named first: tinygltf fails on what it leaves out with a
    // message that blames something else.
    static const char* const read[] = {"KHR_draco_mesh_compression",      "EXT_meshopt_compression",
                                       "KHR_texture_transform",           "KHR_mesh_quantization",
                                       "KHR_materials_emissive_strength", "KHR_materials_ior",
                                       "KHR_materials_specular"};
    for (const std::string& ext : model.extensionsRequired)
        if (std::find(std::begin(read), std::end(read), ext) == std::end(read))
            fail(path.string(), "requires the glTF extension " + ext +
                                    ", which arlight does not read (docs/gltf.md lists what it reads)");
    if (!ok)
        fail(path.string(),
             "cannot read glTF: " + firstLine(err.empty() ? std::string("unknown error") : err));
    if (!warn.empty()) log::debug(path.string() + ": " + firstLine(warn));
    decodeMeshoptViews(path, model);
}

Mesh readGltf(const fs::path& path, bool binary, const fs::path& root,
              std::vector<std::size_t>& needsTangents) {
    tinygltf::Model model;
    loadGltfModel(path, binary, root, model);
    Mesh mesh;
    for (const tinygltf::Material& m : model.materials)
        mesh.materials.push_back(gltfMaterial(path, model, m));
    const int defaultMaterial = static_cast<int>(mesh.materials.size());
    mesh.materials.push_back(Material{});  // for primitives without a material
    bool allHaveNormals = true;

    // Walk the node tree of the default scene (or every root of scene 0 / all nodes if there is none).
    std::function<void(int, const glm::mat4&, int)> visit = [&](int nodeIndex, const glm::mat4& parent,
                                                                int depth) {
        if (nodeIndex < 0 || nodeIndex >= static_cast<int>(model.nodes.size()) || depth > 64)
            fail(path.string(), "glTF node tree is invalid (bad index or a cycle)");
        const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(nodeIndex)];
        const glm::mat4 world = parent * nodeMatrix(node);
        if (node.mesh >= 0) {
            if (node.mesh >= static_cast<int>(model.meshes.size()))
                fail(path.string(), "glTF node refers to a missing mesh");
            for (const tinygltf::Primitive& prim :
                 model.meshes[static_cast<std::size_t>(node.mesh)].primitives)
                appendPrimitive(path, model, prim, world, defaultMaterial, mesh, allHaveNormals,
                                needsTangents);
        }
        for (int child : node.children) visit(child, world, depth + 1);
    };
    std::vector<int> roots;
    const int sceneIndex = model.defaultScene >= 0 ? model.defaultScene : (model.scenes.empty() ? -1 : 0);
    if (sceneIndex >= 0 && sceneIndex < static_cast<int>(model.scenes.size())) {
        roots = model.scenes[static_cast<std::size_t>(sceneIndex)].nodes;
    } else {
        for (int i = 0; i < static_cast<int>(model.nodes.size()); ++i) roots.push_back(i);
    }
    for (int r : roots) visit(r, glm::mat4(1.0f), 0);
    if (!allHaveNormals) mesh.normals.clear();
    mesh.sourceVertex.resize(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.sourceVertex.size(); ++i)
        mesh.sourceVertex[i] = static_cast<std::uint32_t>(i);
    return mesh;
}

}  // namespace

bool isGltfFile(const fs::path& path) {
    const std::string ext = lowerExtension(path);
    return ext == ".gltf" || ext == ".glb";
}

bool insideFolder(const fs::path& file, const fs::path& root) {
    std::error_code ec;
    const fs::path f = fs::weakly_canonical(fs::absolute(file, ec), ec);
    const fs::path r = fs::weakly_canonical(fs::absolute(root, ec), ec);
    if (ec || r.empty()) return false;
    auto fi = f.begin();
    for (auto ri = r.begin(); ri != r.end(); ++ri, ++fi) {
        if (ri->empty()) continue;  // a trailing separator
        if (fi == f.end() || *fi != *ri) return false;
    }
    return true;
}

Mesh readMesh(const fs::path& path, const fs::path& rootIn) {
    const fs::path root =
        rootIn.empty() ? (path.has_parent_path() ? path.parent_path() : fs::path(".")) : rootIn;
    std::error_code ec;
    if (!fs::exists(path, ec)) fail(path.string(), "no such file");
    if (fs::is_directory(path, ec)) fail(path.string(), "is a folder, not a mesh file");
    if (fs::file_size(path, ec) == 0) fail(path.string(), "empty file");
    const std::string ext = lowerExtension(path);
    Mesh mesh;
    std::vector<std::size_t> needsTangents;  // primitives with a normal map and no tangents in the file
    if (ext == ".obj") {
        mesh = readObj(path, root);
        for (std::size_t i = 0; i < mesh.primitives.size(); ++i)
            if (mesh.materials[static_cast<std::size_t>(mesh.primitives[i].material)].normalTexture)
                needsTangents.push_back(i);
    } else if (isGltfFile(path)) {
        mesh = readGltf(path, ext == ".glb", root, needsTangents);
    } else {
        fail(path.string(), "unknown mesh format (use .obj, .gltf or .glb)");
    }
    validate(path, mesh);
    if (!needsTangents.empty()) generateTangents(mesh, needsTangents);
    return mesh;
}

void writeMeshWithValues(const fs::path& path, const Mesh& mesh, const std::vector<float>& values,
                         const std::string& name) {
    if (values.size() != mesh.positions.size())
        fail(path.string(), "internal: " + std::to_string(values.size()) + " values for " +
                                std::to_string(mesh.positions.size()) + " vertices");
    const std::string ext = path.extension().string();
    if (ext != ".ply" && ext != ".obj") fail(path.string(), "mesh output must be .ply or .obj");
    std::string out;
    if (ext == ".obj") {
        char line[160];
        out += "# " + name + " per vertex as a linear grey vertex colour (written by arlight)\n";
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const glm::vec3 p = mesh.positions[i];
            const float v = std::clamp(values[i], 0.0f, 1.0f);
            std::snprintf(line, sizeof line, "v %.7g %.7g %.7g %.6f %.6f %.6f\n", p.x, p.y, p.z, v, v, v);
            out += line;
        }
        for (const glm::vec3& n : mesh.normals) {
            std::snprintf(line, sizeof line, "vn %.6f %.6f %.6f\n", n.x, n.y, n.z);
            out += line;
        }
        for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            const auto a = mesh.indices[t] + 1, b = mesh.indices[t + 1] + 1, c = mesh.indices[t + 2] + 1;
            std::snprintf(line, sizeof line, "f %u//%u %u//%u %u//%u\n", a, a, b, b, c, c);
            out += line;
        }
    } else {
        out = "ply\nformat binary_little_endian 1.0\ncomment " + name + " per vertex (written by arlight)\n";
        out += "element vertex " + std::to_string(mesh.positions.size()) + "\n";
        out += "property float x\nproperty float y\nproperty float z\n";
        out += "property float nx\nproperty float ny\nproperty float nz\n";
        out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
        out += "property float " + name + "\n";
        out += "element face " + std::to_string(mesh.indices.size() / 3) + "\n";
        out += "property list uchar uint vertex_indices\nend_header\n";
        auto put = [&](const void* data, std::size_t n) { out.append(static_cast<const char*>(data), n); };
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            const float v = std::clamp(values[i], 0.0f, 1.0f);
            const glm::vec3 n = i < mesh.normals.size() ? mesh.normals[i] : glm::vec3(0, 1, 0);
            put(&mesh.positions[i], 12);
            put(&n, 12);
            const unsigned char grey = linearToSrgb8(v);
            const unsigned char rgb[3] = {grey, grey, grey};
            put(rgb, 3);
            put(&v, 4);
        }
        for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            const unsigned char three = 3;
            put(&three, 1);
            put(&mesh.indices[t], 12);
        }
    }
    writeFileAtomically(
        path, std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(out.data()), out.size()));
}

}  // namespace arlight::io
