#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "arlight/core/Error.h"
#include "arlight/io/ImageIO.h"
#include "arlight/io/MeshIO.h"

namespace fs = std::filesystem;
using namespace arlight;
using nlohmann::json;

namespace {
fs::path outDir() {
    fs::path d = fs::path(ARLIGHT_TEST_OUTPUT_DIR) / "mesh";
    fs::create_directories(d);
    return d;
}

void expectMeshError(const fs::path& file, const std::string& fragment) {
    try {
        io::readMesh(file);
        ADD_FAILURE() << "no error for " << file;
    } catch (const Error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
        EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    }
}

// A unit quad (two triangles, no normals) in a glTF with two nodes: a parent translated by (10,0,0)
// and a child scaled by 2 that holds the mesh, which has two primitives with different materials.
json makeGltf(const std::string& bufferUri) {
    json j;
    j["asset"] = {{"version", "2.0"}};
    j["scene"] = 0;
    j["scenes"] = json::array({{{"nodes", {0}}}});
    j["nodes"] = json::array(
        {{{"translation", {10.0, 0.0, 0.0}}, {"children", {1}}}, {{"scale", {2.0, 2.0, 2.0}}, {"mesh", 0}}});
    j["meshes"] = json::array(
        {{{"primitives",
           json::array(
               {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"indices", 2}, {"material", 0}},
                {{"attributes", {{"POSITION", 0}}}, {"indices", 3}, {"material", 1}}})}}});
    j["materials"] = json::array(
        {{{"pbrMetallicRoughness",
           {{"baseColorFactor", {0.8, 0.1, 0.1, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.3}}}},
         {{"pbrMetallicRoughness",
           {{"baseColorFactor", {0.9, 0.9, 0.9, 1.0}}, {"metallicFactor", 1.0}, {"roughnessFactor", 0.1}}}}});
    j["buffers"] = json::array({{{"uri", bufferUri}, {"byteLength", 4 * 12 + 4 * 8 + 6 * 2}}});
    j["bufferViews"] = json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
                                    {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 32}},
                                    {{"buffer", 0}, {"byteOffset", 80}, {"byteLength", 6}},
                                    {{"buffer", 0}, {"byteOffset", 86}, {"byteLength", 6}}});
    j["accessors"] =
        json::array({{{"bufferView", 0},
                      {"componentType", 5126},
                      {"count", 4},
                      {"type", "VEC3"},
                      {"min", {0, 0, 0}},
                      {"max", {1, 1, 0}}},
                     {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
                     {{"bufferView", 2}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}},
                     {{"bufferView", 3}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}});
    return j;
}

std::vector<unsigned char> quadBuffer() {
    const float pos[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const float uv[] = {0, 1, 1, 1, 1, 0, 0, 0};
    const std::uint16_t idx[] = {0, 1, 2, 0, 2, 3};
    std::vector<unsigned char> b(sizeof pos + sizeof uv + sizeof idx);
    std::memcpy(b.data(), pos, sizeof pos);
    std::memcpy(b.data() + sizeof pos, uv, sizeof uv);
    std::memcpy(b.data() + sizeof pos + sizeof uv, idx, sizeof idx);
    return b;
}
}  // namespace

TEST(MeshIO, ReadsShippedObjs) {
    const io::Mesh suzanne = io::readMesh(fs::path(ARLIGHT_ASSET_DIR) / "models" / "suzanne.obj");
    EXPECT_EQ(suzanne.triangleCount(), 14842u);
    EXPECT_EQ(suzanne.normals.size(), suzanne.positions.size());
    const io::Mesh bunny = io::readMesh(fs::path(ARLIGHT_ASSET_DIR) / "models" / "bunny.obj");
    EXPECT_EQ(bunny.triangleCount(), 5648u);
    for (const auto& n : bunny.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-4f);
}

TEST(MeshIO, ObjWithoutNormalsGetsAreaWeightedNormals) {
    // A tetrahedron corner: three faces meeting at the origin; one face is twice the area of the others.
    const fs::path p = outDir() / "no-normals.obj";
    std::ofstream(p) << "v 0 0 0\nv 2 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n";
    const io::Mesh m = io::readMesh(p);
    ASSERT_EQ(m.normals.size(), 4u);
    // Face normals: -Z with area 1, -Y with area 1, -X with area 0.5: weighted sum (-0.5, -1, -1).
    const glm::vec3 expected = glm::normalize(glm::vec3(-0.5f, -1.0f, -1.0f));
    EXPECT_NEAR(glm::dot(m.normals[0], expected), 1.0f, 1e-5f);
}

TEST(MeshIO, GltfNodesTransformsPrimitivesAndMaterials) {
    const fs::path dir = outDir();
    const auto buffer = quadBuffer();
    std::ofstream(dir / "quad.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(buffer.data()), static_cast<std::streamsize>(buffer.size()));
    std::ofstream(dir / "quad.gltf") << makeGltf("quad.bin").dump(1);
    const io::Mesh m = io::readMesh(dir / "quad.gltf");
    ASSERT_EQ(m.primitives.size(), 2u);
    EXPECT_EQ(m.triangleCount(), 2u);
    glm::vec3 lo, hi;
    m.bounds(lo, hi);
    EXPECT_NEAR(lo.x, 10.0f, 1e-5f);  // parent translation
    EXPECT_NEAR(hi.x, 12.0f, 1e-5f);  // child scale 2
    EXPECT_NEAR(hi.y, 2.0f, 1e-5f);
    EXPECT_NEAR(m.normals[0].z, 1.0f, 1e-5f);  // computed, counter-clockwise quad faces +Z
    EXPECT_NEAR(m.materials[static_cast<std::size_t>(m.primitives[0].material)].baseColor.r, 0.8f, 1e-6f);
    EXPECT_NEAR(m.materials[static_cast<std::size_t>(m.primitives[1].material)].metallic, 1.0f, 1e-6f);
    EXPECT_NEAR(m.materials[static_cast<std::size_t>(m.primitives[0].material)].roughness, 0.3f, 1e-6f);
}

TEST(MeshIO, GlbBinaryContainer) {
    const auto buffer = quadBuffer();
    json j = makeGltf("");
    j["buffers"][0].erase("uri");
    std::string text = j.dump();
    while (text.size() % 4) text += ' ';
    std::vector<unsigned char> bin = buffer;
    while (bin.size() % 4) bin.push_back(0);
    const std::uint32_t total =
        12 + 8 + static_cast<std::uint32_t>(text.size()) + 8 + static_cast<std::uint32_t>(bin.size());
    std::ofstream out(outDir() / "quad.glb", std::ios::binary);
    auto u32 = [&](std::uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
    u32(0x46546C67);
    u32(2);
    u32(total);
    u32(static_cast<std::uint32_t>(text.size()));
    u32(0x4E4F534A);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    u32(static_cast<std::uint32_t>(bin.size()));
    u32(0x004E4942);
    out.write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
    out.close();
    const io::Mesh m = io::readMesh(outDir() / "quad.glb");
    EXPECT_EQ(m.triangleCount(), 2u);
}

TEST(MeshIO, BadMeshFiles) {
    const fs::path dir = outDir();
    std::ofstream(dir / "empty.obj").close();
    expectMeshError(dir / "empty.obj", "empty file");
    std::ofstream(dir / "nan.obj") << "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n";
    expectMeshError(dir / "nan.obj", "not finite");
    std::ofstream(dir / "nofaces.obj") << "v 0 0 0\nv 1 0 0\n";
    expectMeshError(dir / "nofaces.obj", "no triangles");
    std::ofstream(dir / "missing-buffer.gltf") << makeGltf("nowhere.bin").dump();
    expectMeshError(dir / "missing-buffer.gltf", "cannot read glTF");
    std::ofstream(dir / "broken.gltf") << "{ not json";
    expectMeshError(dir / "broken.gltf", "cannot read glTF");
    expectMeshError(dir / "absent.obj", "no such file");
    std::ofstream(dir / "mesh.ply") << "ply";
    expectMeshError(dir / "mesh.ply", "unknown mesh format");
}

// Accessors whose count or offset would wrap the bounds check around (2^62 elements, an offset near
// 2^64): an error naming the file, not a read out of bounds.
TEST(MeshIO, GltfAccessorsCannotWrapTheBoundsCheck) {
    const fs::path data = fs::path(ARLIGHT_IO_TEST_DATA);
    expectMeshError(data / "huge-count.gltf", "reads past the end of its buffer");
    expectMeshError(data / "huge-offset.gltf", "reads past the end of its buffer");
    // A SCALAR accessor as POSITION: its bounds were checked for one float and three were read (ASan,
    // found by fuzz_gltf and fuzz_glb).
    expectMeshError(data / "scalar-positions.gltf", "glTF accessor 0 (POSITION) has 1 components, not 3");
    // A GLB buffer of length 0 made tinygltf throw std::out_of_range (an "internal error"; fuzz_glb).
    expectMeshError(data / "zero-length-buffer.glb", "cannot read glTF: the file is malformed");
}

// Meshes that rendered as one flat colour with exit 0: every triangle without an area, coordinates whose
// squares overflow a float, a model a picometre across.
TEST(MeshIO, GeometryThatDrawsNothingIsRefused) {
    const fs::path data = fs::path(ARLIGHT_IO_TEST_DATA);
    expectMeshError(data / "degenerate.obj", "all 3 triangles are degenerate (no area): nothing to draw");
    expectMeshError(data / "huge-coordinates.obj",
                    "vertex 1 lies 1e+30 from the origin; beyond 1e+18 float arithmetic overflows");
    expectMeshError(data / "speck.obj", "the model is 1e-12 across, smaller than 1e-09: it has no shape");
    // An index whose triple overflowed an int in the bounds check (UBSan, found by fuzz_obj).
    expectMeshError(data / "huge-index.obj", "a face refers to a vertex that does not exist");
}

// Emission: emissiveFactor times KHR_materials_emissive_strength; none by default.
TEST(MeshIO, GltfEmissionIsItsFactorTimesItsStrength) {
    const io::Mesh m = io::readMesh(fs::path(ARLIGHT_IO_TEST_DATA) / "emissive.gltf");
    EXPECT_EQ(m.materials.front().emissive, glm::vec3(4.0f, 2.0f, 1.0f));
    EXPECT_EQ(io::readMesh(fs::path(ARLIGHT_IO_TEST_DATA) / "triangle.gltf").materials.front().emissive,
              glm::vec3(0.0f));
    // doubleSided: glTF's default is one-sided; an OBJ says nothing and stays two-sided.
    EXPECT_FALSE(m.materials.front().doubleSided);
    EXPECT_TRUE(
        io::readMesh(fs::path(ARLIGHT_ASSET_DIR) / "models" / "bunny.obj").materials.front().doubleSided);
}

// Baked occlusion: the texture (linear, not sRGB-decoded) and its strength.
TEST(MeshIO, GltfOcclusionTextureIsLinearWithItsStrength) {
    const io::Mesh m = io::readMesh(fs::path(ARLIGHT_IO_TEST_DATA) / "occlusion.gltf");
    ASSERT_TRUE(m.materials.front().occlusionTexture);
    EXPECT_NEAR(m.materials.front().occlusionTexture.image->at(1, 1).r, 64.0f / 255.0f, 1e-6f);
    EXPECT_FLOAT_EQ(m.materials.front().occlusionStrength, 0.5f);
}

// A required extension arlight does not read is named (a Draco file said "accessor[0] invalid bufferView").
TEST(MeshIO, AnUnsupportedRequiredExtensionIsNamed) {
    // KTX2 textures (KHR_texture_basisu): no Debian package decodes Basis Universal.
    expectMeshError(fs::path(ARLIGHT_IO_TEST_DATA) / "basisu-required.gltf",
                    "requires the glTF extension KHR_texture_basisu, which arlight does not read");
    // A Draco primitive whose stream is not Draco (its buffer view holds plain indices).
    expectMeshError(fs::path(ARLIGHT_IO_TEST_DATA) / "draco-required.gltf", "cannot decode Draco mesh");
}

// A model reads files in its own folder only: buffers, MTL files and textures outside it (by `..` or by a
// link) are refused by name, without being opened; model.root widens the folder.
TEST(MeshIO, ModelsReadOnlyInsideTheirFolder) {
    const fs::path data = fs::path(ARLIGHT_IO_TEST_DATA) / "outside";
    expectMeshError(data / "escape.gltf", "outside the model's folder");
    expectMeshError(data / "escape.obj", "outside the model's folder");
    expectMeshError(data / "texture.obj", "outside the model's folder");
    // A link in the folder that leads out of it.
    const fs::path dir = outDir() / "linked";
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::create_symlink("/etc/passwd", dir / "quad.bin");
    std::ofstream(dir / "quad.gltf") << makeGltf("quad.bin").dump();
    expectMeshError(dir / "quad.gltf", "outside the model's folder");
    try {
        io::readMesh(data / "escape.gltf");
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).find("root:"),
                  std::string::npos);  // nothing of /etc/passwd's content
        EXPECT_EQ(std::string(e.what()).find("byteLength"), std::string::npos) << e.what();
    }
    // A wider root lets a model use its library's shared folder.
    const fs::path lib = outDir() / "library";
    fs::create_directories(lib / "models");
    const std::vector<unsigned char> bin = quadBuffer();
    std::ofstream(lib / "quad.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
    std::ofstream(lib / "models" / "quad.gltf") << makeGltf("../quad.bin").dump();
    expectMeshError(lib / "models" / "quad.gltf", "outside the model's folder");
    EXPECT_EQ(io::readMesh(lib / "models" / "quad.gltf", lib).positions.size(), 8u);  // two primitives
    EXPECT_TRUE(io::insideFolder(lib / "models" / "quad.gltf", lib));
    EXPECT_FALSE(io::insideFolder(lib / ".." / "x", lib));
}

// A glTF's images get readImage's checks before tinygltf's stb decodes them: a Radiance run of 0 (it would
// hang) and a 69-byte PNG claiming 16384 x 16384 (4 GB) are refused naming the model and the image.
TEST(MeshIO, GltfImagesAreCheckedBeforeTheyAreDecoded) {
    const fs::path data = fs::path(ARLIGHT_IO_TEST_DATA) / "gltf-image";
    expectMeshError(data / "zero-run.gltf", "glTF image 0: Radiance HDR has bad run-length data");
    expectMeshError(data / "huge-png.gltf", "glTF image 0: PNG claims 16384x16384 pixels");
}

// The Blender-made corpus (scripts/blender/material-corpus.py): each file's feature is read as glTF says.
TEST(MeshIO, BlenderCorpusFeaturesAreRead) {
    const fs::path dir = fs::path(ARLIGHT_IO_TEST_DATA) / "corpus";
    const auto material = [&](const char* name) {
        const io::Mesh m = io::readMesh(dir / (std::string(name) + ".glb"));
        EXPECT_EQ(m.primitives.size(), 1u) << name;
        return std::make_pair(m, m.materials.at(static_cast<std::size_t>(m.primitives.at(0).material)));
    };
    EXPECT_TRUE(material("base").second.baseColorTexture);
    const auto [normalMesh, normal] = material("normal");
    EXPECT_TRUE(normal.normalTexture);
    EXPECT_EQ(normalMesh.tangents.size(), normalMesh.positions.size()) << "MikkTSpace tangents made at load";
    EXPECT_GT(normalMesh.positions.size(), 0u);
    EXPECT_TRUE(material("base").first.tangents.empty()) << "no normal map, no tangents";
    EXPECT_TRUE(material("occlusion").second.occlusionTexture);
    const io::Material emissive = material("emissive").second;
    EXPECT_TRUE(emissive.emissiveTexture);
    EXPECT_EQ(emissive.emissive, glm::vec3(4.0f)) << "emissiveFactor 1 times emissive_strength 4";
    const io::Material mask = material("mask").second;
    EXPECT_EQ(mask.alphaMode, io::AlphaMode::Mask);
    EXPECT_FLOAT_EQ(mask.alphaCutoff, 0.5f);
    const io::Material blend = material("blend").second;
    EXPECT_EQ(blend.alphaMode, io::AlphaMode::Blend);
    EXPECT_NEAR(blend.baseColor.a, 0.35f, 1e-6f);
    const io::Material all = material("all").second;
    EXPECT_TRUE(all.baseColorTexture && all.normalTexture && all.occlusionTexture && all.emissiveTexture);
    EXPECT_TRUE(all.doubleSided);
}

namespace {
// The largest distance from a vertex of `a` to the nearest vertex of `b` (brute force: small meshes).
float farthestFromNearest(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
    float worst = 0.0f;
    for (const glm::vec3& p : a) {
        float best = HUGE_VALF;
        for (const glm::vec3& q : b) best = std::min(best, glm::length(p - q));
        worst = std::max(worst, best);
    }
    return worst;
}
}  // namespace

// Draco, meshopt and quantized twins of the same file (made by @gltf-transform/cli 4.5 from all.glb) read
// as the uncompressed one: the same triangles, every vertex within the encoders' quantisation step (14
// bits on a 1 m sphere, 6e-5 m; 16 bits for meshopt and quantize), and the same materials.
TEST(MeshIO, CompressedTwinsMatchTheUncompressedFile) {
    const fs::path dir = fs::path(ARLIGHT_IO_TEST_DATA) / "corpus";
    const io::Mesh plain = io::readMesh(dir / "all.glb");
    for (const char* twin : {"all-draco.glb", "all-meshopt.glb", "all-quantized.glb"}) {
        const io::Mesh m = io::readMesh(dir / twin);
        EXPECT_EQ(m.triangleCount(), plain.triangleCount()) << twin;
        EXPECT_LT(farthestFromNearest(m.positions, plain.positions), 1e-4f) << twin;
        EXPECT_LT(farthestFromNearest(plain.positions, m.positions), 1e-4f) << twin;
        ASSERT_FALSE(m.materials.empty());
        const io::Material& mat = m.materials.at(static_cast<std::size_t>(m.primitives.at(0).material));
        EXPECT_TRUE(mat.baseColorTexture && mat.normalTexture && mat.occlusionTexture) << twin;
        EXPECT_EQ(mat.alphaMode, io::AlphaMode::Mask) << twin;
        EXPECT_EQ(m.tangents.size(), m.positions.size())
            << twin << ": MikkTSpace tangents for the normal map";
    }
}

// An image in a buffer view that extends past its buffer (fuzz_glb found tinygltf hands such bytes to the
// image decoder unchecked) is refused before a byte of it is read.
TEST(MeshIO, AnImageViewPastItsBufferIsRefused) {
    expectMeshError(fs::path(ARLIGHT_IO_TEST_DATA) / "image-view-past-buffer.glb",
                    "its buffer view reads past the end of its buffer");
}

// A GLB whose binary chunk claims more bytes than follow its header (tinygltf compares without the 8-byte
// chunk header and read past the file: fuzz_glb) is refused by name.
TEST(MeshIO, ABinaryChunkPastTheFileIsRefused) {
    expectMeshError(fs::path(ARLIGHT_IO_TEST_DATA) / "bin-chunk-past-end.glb",
                    "the GLB's binary chunk claims 20040 bytes; the file holds 20033");
}

// A compressed stream that is damaged is refused with its file named, not decoded into garbage or a crash.
TEST(MeshIO, DamagedCompressedStreamsAreRefused) {
    const fs::path dir = fs::path(ARLIGHT_IO_TEST_DATA) / "corpus";
    for (const auto& [twin, fragment] :
         {std::pair{"all-draco.glb", "Draco"}, std::pair{"all-meshopt.glb", "meshopt"}}) {
        std::ifstream in(dir / twin, std::ios::binary);
        std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        // The compressed geometry's bytes (the Draco stream's buffer view, the meshopt streams' ranges)
        // overwritten with a pattern.
        std::uint32_t jsonLength = 0;
        std::memcpy(&jsonLength, bytes.data() + 12, 4);
        const json j = json::parse(std::string(bytes.data() + 20, jsonLength));
        const std::size_t bin = 20 + jsonLength + 8;
        std::vector<std::pair<std::size_t, std::size_t>> ranges;  // (offset in the binary chunk, length)
        for (const json& prim : j["meshes"][0]["primitives"])
            if (prim.contains("extensions")) {
                const json& view =
                    j["bufferViews"]
                     [prim["extensions"]["KHR_draco_mesh_compression"]["bufferView"].get<int>()];
                ranges.emplace_back(view.value("byteOffset", 0), view["byteLength"].get<std::size_t>());
            }
        for (const json& view : j["bufferViews"])
            if (view.contains("extensions")) {
                const json& e = view["extensions"]["EXT_meshopt_compression"];
                ranges.emplace_back(e.value("byteOffset", 0), e["byteLength"].get<std::size_t>());
            }
        ASSERT_FALSE(ranges.empty()) << twin;
        for (const auto& [offset, length] : ranges)
            for (std::size_t i = 0; i < length; ++i)
                bytes[bin + offset + i] = static_cast<char>(0xA5 ^ (i * 7));
        const fs::path bad = outDir() / (std::string("damaged-") + twin);
        std::ofstream(bad, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        expectMeshError(bad, fragment);
    }
}

// triangleOpacity: what a material's alpha leaves of each triangle. A MASK texture opaque on its left half
// over a quad cut along its diagonal leaves 3/4 of the triangle on the left and 1/4 of the other (areas of
// the triangles' parts with u < 1/2), within the 1/16 of its 16 points; BLEND leaves its mean alpha.
TEST(MeshIO, TriangleOpacityIsTheShareTheAlphaLeaves) {
    io::Mesh q;
    q.positions = {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
    q.uvs = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
    q.indices = {0, 1, 2, 0, 2, 3};  // the first holds u <= v, the second u >= v
    q.primitives = {{0, 6, 0}};
    q.materials.resize(1);
    auto img = std::make_shared<ImageRGBA>(8, 8, glm::vec4(1.0f));
    for (int y = 0; y < 8; ++y)
        for (int x = 4; x < 8; ++x) img->at(x, y).a = 0.0f;
    q.materials[0].baseColorTexture.image = img;
    EXPECT_EQ(io::triangleOpacity(q), std::vector<float>(2, 1.0f)) << "OPAQUE ignores alpha";
    q.materials[0].alphaMode = io::AlphaMode::Mask;
    const std::vector<float> mask = io::triangleOpacity(q);
    EXPECT_NEAR(mask[0], 0.75f, 1.0f / 16.0f);
    EXPECT_NEAR(mask[1], 0.25f, 1.0f / 16.0f);
    q.materials[0].alphaMode = io::AlphaMode::Blend;
    q.materials[0].baseColorTexture = io::TextureRef{};
    q.materials[0].baseColor.a = 0.3f;
    for (const float o : io::triangleOpacity(q)) EXPECT_NEAR(o, 0.3f, 1e-6f);
}

// sourceVertex: each loaded vertex's place in the file's own list. Suzanne's first face is `f 3//3 1//1
// 2//2`, so the loader's first vertices are the file's third, first and second; a glTF's are in order.
TEST(MeshIO, LoadedVerticesKnowTheirPlaceInTheFile) {
    const io::Mesh obj = io::readMesh(fs::path(ARLIGHT_ASSET_DIR) / "models" / "suzanne.obj");
    ASSERT_EQ(obj.sourceVertex.size(), obj.positions.size());
    EXPECT_EQ(obj.sourceVertex[0], 2u);
    EXPECT_EQ(obj.sourceVertex[1], 0u);
    EXPECT_EQ(obj.sourceVertex[2], 1u);
    EXPECT_NEAR(obj.positions[1].x, 0.232957f, 1e-6f) << "the file's first `v` line";
    const io::Mesh gltf = io::readMesh(fs::path(ARLIGHT_IO_TEST_DATA) / "corpus" / "base.glb");
    ASSERT_EQ(gltf.sourceVertex.size(), gltf.positions.size());
    for (std::size_t i = 0; i < gltf.sourceVertex.size(); ++i) ASSERT_EQ(gltf.sourceVertex[i], i);
}

// KHR_materials_ior and KHR_materials_specular: F0 = ((ior - 1) / (ior + 1))^2 times specularFactor, tinted
// by specularColorFactor; the defaults give glTF's 0.04; a colour that is not 3 numbers is refused.
TEST(MeshIO, GltfIorAndSpecularSetTheDielectricF0) {
    const fs::path dir = outDir();
    const auto buffer = quadBuffer();
    std::ofstream(dir / "quad.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(buffer.data()), static_cast<std::streamsize>(buffer.size()));
    json j = makeGltf("quad.bin");
    j["materials"][0]["extensions"] = {
        {"KHR_materials_ior", {{"ior", 2.0}}},
        {"KHR_materials_specular", {{"specularFactor", 0.5}, {"specularColorFactor", {1.0, 0.5, 0.25}}}}};
    std::ofstream(dir / "specular.gltf") << j.dump();
    const io::Mesh m = io::readMesh(dir / "specular.gltf");
    const io::Material& tinted = m.materials[static_cast<std::size_t>(m.primitives[0].material)];
    EXPECT_NEAR(tinted.specularF0, (1.0f / 9.0f) * 0.5f, 1e-6f);
    EXPECT_EQ(tinted.specularColor, glm::vec3(1.0f, 0.5f, 0.25f));
    const io::Material& plain = m.materials[static_cast<std::size_t>(m.primitives[1].material)];
    EXPECT_NEAR(plain.specularF0, 0.04f, 1e-6f);
    EXPECT_EQ(plain.specularColor, glm::vec3(1.0f));
    j["materials"][0]["extensions"]["KHR_materials_specular"]["specularColorFactor"] = {1.0, 0.5};
    std::ofstream(dir / "bad-specular.gltf") << j.dump();
    expectMeshError(dir / "bad-specular.gltf", "specularColorFactor must be 3 numbers");
}

// An OBJ's MTL: `norm` (a tangent-space normal map: MikkTSpace tangents are made for it), `Ke` emission, and
// `d` below 1 (drawn see-through, as BLEND).
TEST(MeshIO, ObjMaterialNormalMapEmissionAndDissolve) {
    const fs::path dir = outDir() / "objmtl";
    fs::create_directories(dir);
    const std::vector<unsigned char> flat = {128, 128, 255, 255, 128, 128, 255, 255,
                                             128, 128, 255, 255, 128, 128, 255, 255};
    io::writePngRgba8(dir / "n.png", 2, 2, flat);
    std::ofstream(dir / "quad.mtl") << "newmtl m\nKd 0.5 0.5 0.5\nKe 1 0.5 0\nd 0.5\nnorm n.png\n";
    std::ofstream(dir / "quad.obj")
        << "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
           "vt 0 1\nvn 0 0 1\nusemtl m\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
    const io::Mesh m = io::readMesh(dir / "quad.obj");
    const io::Material& mat = m.materials.at(static_cast<std::size_t>(m.primitives.at(0).material));
    ASSERT_TRUE(mat.normalTexture);
    EXPECT_EQ(mat.emissive, glm::vec3(1.0f, 0.5f, 0.0f));
    EXPECT_EQ(mat.alphaMode, io::AlphaMode::Blend);
    EXPECT_FLOAT_EQ(mat.baseColor.a, 0.5f);
    ASSERT_EQ(m.tangents.size(), m.positions.size());
    // u runs along +x (the OBJ's v is flipped on load, as images go down): the tangent is +x.
    for (const glm::vec4& t : m.tangents) EXPECT_NEAR(t.x, 1.0f, 1e-5f);
}
