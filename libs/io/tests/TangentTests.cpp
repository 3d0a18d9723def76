// MikkTSpace tangents (io/Tangents.h) against analytic frames and against Blender's own MikkTSpace
// (scripts/blender/tangent-reference.py wrote the reference file's TANGENT).
#include <gtest/gtest.h>

#include <filesystem>
#include <glm/geometric.hpp>

#include "arlight/io/MeshIO.h"
#include "arlight/io/Tangents.h"

namespace fs = std::filesystem;
using namespace arlight;

namespace {
std::vector<glm::vec4> cornerTangents(const io::Mesh& m) {
    return io::mikkTSpaceCorners(m.positions, m.normals, m.uvs, m.indices);
}

// A unit quad in the z = 0 plane facing +Z, u along +X and v (glTF: down the image) along -Y.
io::Mesh quad(bool mirrorU) {
    io::Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    m.normals.assign(4, glm::vec3(0, 0, 1));
    m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    if (mirrorU)
        for (glm::vec2& uv : m.uvs) uv.x = 1.0f - uv.x;
    m.indices = {0, 1, 2, 0, 2, 3};
    m.primitives = {{0, 6, 0}};
    m.materials.resize(1);
    return m;
}
}  // namespace

// The glTF frame: tangent along +u; bitangent = w n x t along the image's up (v decreasing).
TEST(Tangents, AFlatQuadHasTheAnalyticFrame) {
    for (const bool mirror : {false, true}) {
        const io::Mesh m = quad(mirror);
        const std::vector<glm::vec4> t = cornerTangents(m);
        ASSERT_EQ(t.size(), 6u);
        for (const glm::vec4& v : t) {
            const glm::vec3 expected = mirror ? glm::vec3(-1, 0, 0) : glm::vec3(1, 0, 0);
            EXPECT_NEAR(glm::length(glm::vec3(v) - expected), 0.0f, 1e-6f);
            // The bitangent points up the image (+Y) either way: a mirrored u flips w.
            const glm::vec3 bitangent = v.w * glm::cross(glm::vec3(0, 0, 1), glm::vec3(v));
            EXPECT_NEAR(glm::length(bitangent - glm::vec3(0, 1, 0)), 0.0f, 1e-6f) << "mirror " << mirror;
        }
    }
}

// Every corner of Suzanne (mirrored UVs on one half, faces with no UV area on an ear) gets the tangent and
// sign Blender's MikkTSpace gave it.
TEST(Tangents, MikkTSpaceMatchesBlender) {
    const io::Mesh m = io::readMesh(fs::path(ARLIGHT_IO_TEST_DATA) / "mikktspace-suzanne.gltf");
    ASSERT_EQ(m.tangents.size(), m.positions.size()) << "the file's TANGENT is read";
    const std::vector<glm::vec4> t = cornerTangents(m);
    int signs = 0, negative = 0, worse = 0;
    float worst = 0.0f;
    for (std::size_t k = 0; k < t.size(); ++k) {
        const glm::vec4 want = m.tangents[m.indices[k]];
        const float err = glm::length(glm::vec3(t[k]) - glm::vec3(want));
        worst = std::max(worst, err);
        if (err > 1e-3f) ++worse;
        signs += t[k].w != want.w;
        negative += want.w < 0.0f;
    }
    EXPECT_EQ(worse, 0) << "corners off by more than 1e-3; worst " << worst;
    EXPECT_EQ(signs, 0) << "corners with the other handedness";
    EXPECT_GT(negative, 1000) << "both orientations are present (the mirrored half)";
    EXPECT_LT(worst, 1e-4f);
}

// generateTangents splits a vertex whose corners need different tangents and leaves the others alone.
TEST(Tangents, GenerateSplitsVerticesAtAMirrorSeam) {
    // Two quads side by side sharing the edge x = 1, the second with its u mirrored about that edge, so the
    // shared vertices have the same uv, and their two triangles' tangents are opposite.
    io::Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}, {2, 1, 0}};
    m.normals.assign(6, glm::vec3(0, 0, 1));
    m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}, {0, 1}, {0, 0}};
    const std::vector<std::uint32_t> before = {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2};
    m.indices = before;
    m.primitives = {{0, 12, 0}};
    m.materials.resize(1);
    m.materials[0].normalTexture.image = std::make_shared<const ImageRGBA>(1, 1, glm::vec4(0.5f, 0.5f, 1, 1));
    const std::size_t first[] = {0};
    io::generateTangents(m, first);
    EXPECT_EQ(m.positions.size(), 8u) << "the two seam vertices are split";
    ASSERT_EQ(m.tangents.size(), m.positions.size());
    for (std::size_t k = 0; k < m.indices.size(); ++k) {
        const glm::vec4 t = m.tangents[m.indices[k]];
        EXPECT_NEAR(std::abs(t.x), 1.0f, 1e-6f);
        EXPECT_EQ(t.x > 0.0f, k < 6) << "corner " << k;
        EXPECT_EQ(m.positions[m.indices[k]], m.positions[before[k]]) << "a split vertex is a copy";
    }
}
