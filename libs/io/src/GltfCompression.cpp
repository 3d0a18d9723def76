#include "GltfCompression.h"

#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>
#include <meshoptimizer.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <string>

#include "arlight/core/Error.h"

namespace arlight::io {
namespace fs = std::filesystem;

namespace {
constexpr const char* kDraco = "KHR_draco_mesh_compression";
constexpr const char* kMeshopt = "EXT_meshopt_compression";

// Reads one Draco attribute (by its unique id) into `out`, `components` floats per point (a missing
// component is 0, alpha 1).
template <class T>
void dracoAttribute(const fs::path& path, const draco::Mesh& mesh, const tinygltf::Value& ids,
                    const char* name, std::vector<T>& out) {
    if (!ids.Has(name)) return;
    const tinygltf::Value& id = ids.Get(name);
    if (!id.IsInt() || id.Get<int>() < 0)
        fail(path.string(), std::string("Draco attribute ") + name + " has no valid id");
    const draco::PointAttribute* a = mesh.GetAttributeByUniqueId(static_cast<std::uint32_t>(id.Get<int>()));
    if (!a) fail(path.string(), std::string("Draco attribute ") + name + " is not in the compressed mesh");
    constexpr int n = T::length();
    out.assign(mesh.num_points(), T(0.0f));
    float values[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    for (draco::PointIndex i(0); i < mesh.num_points(); ++i) {
        if (!a->ConvertValue<float>(a->mapped_index(i),
                                    static_cast<int8_t>(std::min<int>(n, a->num_components())), values))
            fail(path.string(), std::string("Draco attribute ") + name + " cannot be read as numbers");
        T& v = out[i.value()];
        for (int c = 0; c < n; ++c) v[c] = c < a->num_components() ? values[c] : (c == 3 ? 1.0f : 0.0f);
    }
}
}  // namespace

std::span<const unsigned char> bufferViewBytes(const fs::path& path, const tinygltf::Model& model,
                                               int index) {
    if (index < 0 || index >= static_cast<int>(model.bufferViews.size()))
        fail(path.string(), "glTF buffer view " + std::to_string(index) + " does not exist");
    const tinygltf::BufferView& bv = model.bufferViews[static_cast<std::size_t>(index)];
    if (bv.buffer < 0 || bv.buffer >= static_cast<int>(model.buffers.size()))
        fail(path.string(), "glTF buffer view refers to a missing buffer");
    const std::vector<unsigned char>& data = model.buffers[static_cast<std::size_t>(bv.buffer)].data;
    if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
        fail(path.string(),
             "glTF buffer view " + std::to_string(index) + " reads past the end of its buffer");
    return {data.data() + bv.byteOffset, bv.byteLength};
}

void checkGlbChunks(const fs::path& path, std::span<const unsigned char> file) {
    if (file.size() < 20) return;
    std::uint32_t length = 0, jsonLength = 0;
    std::memcpy(&length, file.data() + 8, 4);
    std::memcpy(&jsonLength, file.data() + 12, 4);
    const std::uint64_t end = std::min<std::uint64_t>(length, file.size()), bin = 20ull + jsonLength;
    if (bin + 8 > end) return;  // no binary chunk (or a JSON chunk tinygltf refuses itself)
    std::uint32_t binLength = 0;
    std::memcpy(&binLength, file.data() + bin, 4);
    if (bin + 8 + binLength > end)
        fail(path.string(), "the GLB's binary chunk claims " + std::to_string(binLength) +
                                " bytes; the file holds " + std::to_string(end - bin - 8) +
                                " after its header");
}

bool isDracoPrimitive(const tinygltf::Primitive& prim) {
    return prim.extensions.count(kDraco) != 0;
}

GltfPrimitiveData decodeDracoPrimitive(const fs::path& path, const tinygltf::Model& model,
                                       const tinygltf::Primitive& prim) {
    const tinygltf::Value& ext = prim.extensions.at(kDraco);
    if (!ext.Has("bufferView") || !ext.Get("bufferView").IsInt() || !ext.Has("attributes") ||
        !ext.Get("attributes").IsObject())
        fail(path.string(), "KHR_draco_mesh_compression needs a bufferView and attributes");
    const std::span<const unsigned char> bytes =
        bufferViewBytes(path, model, ext.Get("bufferView").Get<int>());
    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok())
        fail(path.string(), "cannot decode Draco mesh: " + decoded.status().error_msg_string());
    const draco::Mesh& mesh = *decoded.value();
    const tinygltf::Value& ids = ext.Get("attributes");
    GltfPrimitiveData d;
    dracoAttribute(path, mesh, ids, "POSITION", d.positions);
    if (d.positions.empty()) fail(path.string(), "the Draco mesh has no POSITION");
    dracoAttribute(path, mesh, ids, "NORMAL", d.normals);
    dracoAttribute(path, mesh, ids, "TEXCOORD_0", d.uvs);
    dracoAttribute(path, mesh, ids, "TEXCOORD_1", d.uvs1);
    dracoAttribute(path, mesh, ids, "COLOR_0", d.colors);
    dracoAttribute(path, mesh, ids, "TANGENT", d.tangents);
    d.indexed = true;
    d.indices.reserve(3 * static_cast<std::size_t>(mesh.num_faces()));
    for (draco::FaceIndex f(0); f < mesh.num_faces(); ++f)
        for (int k = 0; k < 3; ++k) d.indices.push_back(mesh.face(f)[k].value());
    return d;  // appendPrimitive checks every index against the vertex count
}

namespace {
// Neutralises, in the parsed JSON, what tinygltf cannot read; whether anything changed.
bool prepareJson(nlohmann::json& j) {
    bool changed = false;
    if (j.contains("meshes") && j["meshes"].is_array())
        for (auto& mesh : j["meshes"]) {
            if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
            for (auto& prim : mesh["primitives"])
                if (prim.is_object() && prim.contains("extensions") && prim["extensions"].is_object() &&
                    prim["extensions"].contains(kDraco))
                    changed = prim.erase("indices") > 0 || changed;
        }
    if (j.contains("buffers") && j["buffers"].is_array())
        for (auto& buffer : j["buffers"])
            if (buffer.is_object() && !buffer.contains("uri") && buffer.contains("extensions") &&
                buffer["extensions"].is_object() && buffer["extensions"].contains(kMeshopt)) {
                buffer["uri"] = "data:application/octet-stream;base64,AA==";
                buffer["byteLength"] = 1;
                changed = true;
            }
    return changed;
}
}  // namespace

std::optional<std::vector<unsigned char>> prepareForTinyGltf(std::span<const unsigned char> file,
                                                             bool binary) {
    // GLB: a 12-byte header, then chunks of (length, type, data); the first is the JSON.
    std::size_t jsonBegin = 0, jsonLength = file.size();
    if (binary) {
        if (file.size() < 20) return std::nullopt;
        std::uint32_t length = 0, type = 0;
        std::memcpy(&length, file.data() + 12, 4);
        std::memcpy(&type, file.data() + 16, 4);
        if (type != 0x4E4F534Au || length > file.size() - 20) return std::nullopt;
        jsonBegin = 20, jsonLength = length;
    }
    const std::string text(reinterpret_cast<const char*>(file.data()) + jsonBegin, jsonLength);
    if (text.find(kDraco) == std::string::npos && text.find(kMeshopt) == std::string::npos)
        return std::nullopt;
    nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !prepareJson(j)) return std::nullopt;
    std::string json = j.dump();
    if (!binary) return std::vector<unsigned char>(json.begin(), json.end());
    while (json.size() % 4) json.push_back(' ');
    const std::size_t rest = jsonBegin + jsonLength;  // the chunks after the JSON, unchanged
    std::vector<unsigned char> out(file.begin(), file.begin() + 12);
    const std::uint32_t length = static_cast<std::uint32_t>(json.size()), type = 0x4E4F534Au;
    out.insert(out.end(), reinterpret_cast<const unsigned char*>(&length),
               reinterpret_cast<const unsigned char*>(&length) + 4);
    out.insert(out.end(), reinterpret_cast<const unsigned char*>(&type),
               reinterpret_cast<const unsigned char*>(&type) + 4);
    out.insert(out.end(), json.begin(), json.end());
    out.insert(out.end(), file.begin() + static_cast<std::ptrdiff_t>(rest), file.end());
    const std::uint32_t total = static_cast<std::uint32_t>(out.size());
    std::memcpy(out.data() + 8, &total, 4);
    return out;
}

namespace {
// One meshopt buffer view decoded (the extension's checks first: meshoptimizer asserts them).
std::vector<unsigned char> decodeMeshoptView(const fs::path& path, const tinygltf::Model& model,
                                             const tinygltf::Value& e, std::size_t& budget) {
    const auto integer = [&](const char* key, bool required) -> std::size_t {
        if (!e.Has(key)) {
            if (required) fail(path.string(), std::string("EXT_meshopt_compression needs ") + key);
            return 0;
        }
        const tinygltf::Value& v = e.Get(key);
        if (!v.IsNumber() || v.GetNumberAsDouble() < 0.0 || v.GetNumberAsDouble() > 4e9)
            fail(path.string(), std::string("EXT_meshopt_compression ") + key + " is not a count");
        return static_cast<std::size_t>(v.GetNumberAsDouble());
    };
    const std::size_t buffer = integer("buffer", true), offset = integer("byteOffset", false),
                      length = integer("byteLength", true), stride = integer("byteStride", true),
                      count = integer("count", true);
    const std::string mode =
        e.Has("mode") && e.Get("mode").IsString() ? e.Get("mode").Get<std::string>() : "";
    const std::string filter =
        e.Has("filter") && e.Get("filter").IsString() ? e.Get("filter").Get<std::string>() : "NONE";
    if (buffer >= model.buffers.size())
        fail(path.string(), "EXT_meshopt_compression refers to a missing buffer");
    const std::vector<unsigned char>& data = model.buffers[buffer].data;
    if (offset > data.size() || length > data.size() - offset)
        fail(path.string(), "EXT_meshopt_compression reads past the end of its buffer");
    const bool attributes = mode == "ATTRIBUTES", indices = mode == "TRIANGLES" || mode == "INDICES";
    if (!attributes && !indices)
        fail(path.string(), "EXT_meshopt_compression mode '" + mode + "' is unknown");
    if (attributes ? (stride == 0 || stride > 256 || stride % 4 != 0) : (stride != 2 && stride != 4))
        fail(path.string(),
             "EXT_meshopt_compression byteStride " + std::to_string(stride) + " is not valid for " + mode);
    if (mode == "TRIANGLES" && count % 3 != 0)
        fail(path.string(), "EXT_meshopt_compression TRIANGLES count is not a multiple of 3");
    if (count > budget / stride) fail(path.string(), "EXT_meshopt_compression decodes to more than 1 GiB");
    budget -= count * stride;
    std::vector<unsigned char> out(count * stride);
    const unsigned char* src = data.data() + offset;
    const int rc = attributes ? meshopt_decodeVertexBuffer(out.data(), count, stride, src, length)
                   : mode == "TRIANGLES"
                       ? meshopt_decodeIndexBuffer(out.data(), count, stride, src, length)
                       : meshopt_decodeIndexSequence(out.data(), count, stride, src, length);
    if (rc != 0)
        fail(path.string(),
             "cannot decode EXT_meshopt_compression " + mode + " data (error " + std::to_string(rc) + ")");
    if (filter == "OCTAHEDRAL" && attributes && (stride == 4 || stride == 8))
        meshopt_decodeFilterOct(out.data(), count, stride);
    else if (filter == "QUATERNION" && attributes && stride == 8)
        meshopt_decodeFilterQuat(out.data(), count, stride);
    else if (filter == "EXPONENTIAL" && attributes)
        meshopt_decodeFilterExp(out.data(), count, stride);
    else if (filter != "NONE")
        fail(path.string(), "EXT_meshopt_compression filter '" + filter + "' does not fit its byteStride");
    return out;
}
}  // namespace

void decodeMeshoptViews(const fs::path& path, tinygltf::Model& model) {
    std::size_t budget = kMaxMeshoptBytes;
    for (tinygltf::BufferView& view : model.bufferViews) {
        const auto it = view.extensions.find(kMeshopt);
        if (it == view.extensions.end()) continue;
        std::vector<unsigned char> decoded = decodeMeshoptView(path, model, it->second, budget);
        view.byteLength = decoded.size();
        view.byteOffset = 0;
        view.extensions.erase(it);
        tinygltf::Buffer buffer;
        buffer.data = std::move(decoded);
        model.buffers.push_back(std::move(buffer));
        view.buffer = static_cast<int>(model.buffers.size()) - 1;
    }
}

}  // namespace arlight::io
