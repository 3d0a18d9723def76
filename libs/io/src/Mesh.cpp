#include "arlight/io/Mesh.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <unordered_map>

namespace arlight::io {

void Mesh::bounds(glm::vec3& min, glm::vec3& max) const {
    min = glm::vec3(std::numeric_limits<float>::max());
    max = glm::vec3(std::numeric_limits<float>::lowest());
    for (const auto& p : positions) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
}

glm::vec4 TextureRef::nearest(const glm::vec2& uvIn) const {
    const glm::vec2 uv = apply(uvIn);
    const auto texel = [](float t, int size, Wrap wrap) {
        const float x = t * static_cast<float>(size);
        const float f = std::isfinite(x) ? std::floor(x) : 0.0f;
        long i = static_cast<long>(std::clamp(f, -1e9f, 1e9f));
        const long n = size;
        switch (wrap) {
            case Wrap::ClampToEdge:
                return static_cast<int>(std::clamp(i, 0L, n - 1));
            case Wrap::MirroredRepeat: {
                const long m = ((i % (2 * n)) + 2 * n) % (2 * n);
                return static_cast<int>(m < n ? m : 2 * n - 1 - m);
            }
            default:
                return static_cast<int>(((i % n) + n) % n);
        }
    };
    return image->at(texel(uv.x, image->width(), wrapS), texel(uv.y, image->height(), wrapT));
}

std::vector<float> triangleOpacity(const Mesh& mesh) {
    std::vector<float> out(mesh.indices.size() / 3, 1.0f);
    for (const Primitive& prim : mesh.primitives) {
        const Material& m = mesh.materials.at(static_cast<std::size_t>(prim.material));
        if (m.alphaMode == AlphaMode::Opaque) continue;
        const TextureRef& tex = m.baseColorTexture;
        const std::vector<glm::vec2>& set = tex.texCoord == 1 && !mesh.uvs1.empty() ? mesh.uvs1 : mesh.uvs;
        for (std::uint32_t t = prim.firstIndex / 3; t < (prim.firstIndex + prim.indexCount) / 3; ++t) {
            const std::uint32_t* v = &mesh.indices[3 * static_cast<std::size_t>(t)];
            float sum = 0.0f;
            // 16 points: the centroids of the triangle cut into 16 equal triangles (10 up, 6 down).
            for (int k = 0; k < 16; ++k) {
                const bool up = k < 10;
                int i = 0, j = up ? k : k - 10;
                for (int row = up ? 4 : 3; j >= row; j -= row--) ++i;  // (i, j) with i + j < rows
                const float shift = up ? 1.0f / 3.0f : 2.0f / 3.0f;
                const float w1 = (static_cast<float>(i) + shift) / 4.0f,
                            w2 = (static_cast<float>(j) + shift) / 4.0f;
                const float w0 = 1.0f - w1 - w2;
                float alpha = m.baseColor.a;
                if (tex && v[0] < set.size() && v[1] < set.size() && v[2] < set.size())
                    alpha *= tex.nearest(w0 * set[v[0]] + w1 * set[v[1]] + w2 * set[v[2]]).a;
                if (mesh.colors.size() == mesh.positions.size())
                    alpha *= w0 * mesh.colors[v[0]].a + w1 * mesh.colors[v[1]].a + w2 * mesh.colors[v[2]].a;
                sum += m.alphaMode == AlphaMode::Mask ? (alpha >= m.alphaCutoff ? 1.0f : 0.0f) : alpha;
            }
            out[t] = std::clamp(sum / 16.0f, 0.0f, 1.0f);
        }
    }
    return out;
}

std::uint32_t Mesh::duplicateVertex(std::uint32_t v) {
    const auto copy = [&](auto& attribute) {
        if (attribute.size() == positions.size()) attribute.push_back(attribute[v]);
    };
    const std::uint32_t index = static_cast<std::uint32_t>(positions.size());
    copy(normals), copy(uvs), copy(tangents), copy(uvs1), copy(colors), copy(sourceVertex);
    positions.push_back(positions[v]);
    return index;
}

namespace {
struct PositionHash {
    std::size_t operator()(const glm::vec3& p) const {
        auto h = [](float f) { return std::hash<float>()(f); };
        return h(p.x) * 73856093u ^ h(p.y) * 19349663u ^ h(p.z) * 83492791u;
    }
};
}  // namespace

void computeNormals(Mesh& mesh) {
    // Weld by exact position so that vertices split by UV seams get the same normal.
    std::unordered_map<glm::vec3, std::uint32_t, PositionHash> weld;
    std::vector<std::uint32_t> group(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        group[i] = weld.emplace(mesh.positions[i], static_cast<std::uint32_t>(weld.size())).first->second;
    std::vector<glm::dvec3> sum(weld.size(), glm::dvec3(0.0));
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const glm::dvec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                         c = mesh.positions[mesh.indices[t + 2]];
        const glm::dvec3 n = glm::cross(b - a, c - a);  // length = twice the area
        for (int k = 0; k < 3; ++k) sum[group[mesh.indices[t + static_cast<std::size_t>(k)]]] += n;
    }
    mesh.normals.resize(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::dvec3 n = sum[group[i]];
        const double len = glm::length(n);
        mesh.normals[i] = len > 0.0 ? glm::vec3(n / len) : glm::vec3(0, 1, 0);
    }
}

}  // namespace arlight::io
