#include "arlight/io/Shapes.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <map>
#include <utility>

namespace arlight::io {

namespace {
constexpr float TWO_PI = 6.28318530717958647f;

void finish(Mesh& m) {
    m.primitives.assign(1, {0, static_cast<std::uint32_t>(m.indices.size()), 0});
    m.materials.assign(1, Material{});
    if (m.uvs.size() != m.positions.size()) m.uvs.resize(m.positions.size(), glm::vec2(0.0f));
}
}  // namespace

Mesh uvSphere(float r, int rings, int segments) {
    Mesh m;
    for (int i = 0; i <= rings; ++i) {
        const float theta = 0.5f * TWO_PI * static_cast<float>(i) / static_cast<float>(rings);
        for (int j = 0; j <= segments; ++j) {
            const float phi = TWO_PI * static_cast<float>(j) / static_cast<float>(segments);
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                              std::sin(theta) * std::sin(phi));
            m.positions.push_back(r * n);
            m.normals.push_back(n);
            m.uvs.emplace_back(static_cast<float>(j) / static_cast<float>(segments),
                               static_cast<float>(i) / static_cast<float>(rings));
        }
    }
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const auto a = static_cast<std::uint32_t>(i * (segments + 1) + j);
            const auto b = a + static_cast<std::uint32_t>(segments + 1);
            m.indices.insert(m.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
        }
    finish(m);
    return m;
}

Mesh planeGrid(float size, int n) {
    Mesh m;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const float u = static_cast<float>(j) / static_cast<float>(n - 1),
                        v = static_cast<float>(i) / static_cast<float>(n - 1);
            m.positions.emplace_back((u - 0.5f) * size, 0.0f, (v - 0.5f) * size);
            m.normals.emplace_back(0.0f, 1.0f, 0.0f);
            m.uvs.emplace_back(u, v);
        }
    for (int i = 0; i + 1 < n; ++i)
        for (int j = 0; j + 1 < n; ++j) {
            const auto a = static_cast<std::uint32_t>(i * n + j), b = a + static_cast<std::uint32_t>(n);
            // +Y faces: (a, b, a+1) is counter-clockwise seen from above.
            m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    finish(m);
    return m;
}

Mesh torus(float R, float r, int u, int v) {
    Mesh m;
    for (int i = 0; i < u; ++i) {
        const float a = TWO_PI * static_cast<float>(i) / static_cast<float>(u);
        const glm::vec3 ring(std::cos(a), 0.0f, std::sin(a));
        for (int j = 0; j < v; ++j) {
            const float b = TWO_PI * static_cast<float>(j) / static_cast<float>(v);
            const glm::vec3 n = std::cos(b) * ring + glm::vec3(0.0f, std::sin(b), 0.0f);
            m.positions.push_back(R * ring + r * n);
            m.normals.push_back(n);
            m.uvs.emplace_back(static_cast<float>(i) / static_cast<float>(u),
                               static_cast<float>(j) / static_cast<float>(v));
        }
    }
    for (int i = 0; i < u; ++i)
        for (int j = 0; j < v; ++j) {
            const auto a = static_cast<std::uint32_t>(i * v + j);
            const auto b = static_cast<std::uint32_t>(((i + 1) % u) * v + j);
            const auto a1 = static_cast<std::uint32_t>(i * v + (j + 1) % v);
            const auto b1 = static_cast<std::uint32_t>(((i + 1) % u) * v + (j + 1) % v);
            m.indices.insert(m.indices.end(), {a, a1, b, b, a1, b1});
        }
    finish(m);
    return m;
}

void flipInsideOut(Mesh& m) {
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) std::swap(m.indices[t + 1], m.indices[t + 2]);
    for (auto& n : m.normals) n = -n;
}

Mesh subdivide(const Mesh& in) {
    Mesh m;
    m.positions = in.positions;
    m.uvs = in.uvs;
    m.uvs.resize(m.positions.size(), glm::vec2(0.0f));
    m.materials = in.materials;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> edgeVertex;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
        const auto key = std::minmax(a, b);
        auto [it, inserted] = edgeVertex.try_emplace({key.first, key.second}, 0);
        if (inserted) {
            it->second = static_cast<std::uint32_t>(m.positions.size());
            m.positions.push_back(0.5f * (m.positions[a] + m.positions[b]));
            m.uvs.push_back(0.5f * (m.uvs[a] + m.uvs[b]));
        }
        return it->second;
    };
    for (const Primitive& p : in.primitives) {
        const auto first = static_cast<std::uint32_t>(m.indices.size());
        for (std::uint32_t t = p.firstIndex; t + 2 < p.firstIndex + p.indexCount; t += 3) {
            const std::uint32_t a = in.indices[t], b = in.indices[t + 1], c = in.indices[t + 2];
            const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
            m.indices.insert(m.indices.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
        }
        m.primitives.push_back({first, static_cast<std::uint32_t>(m.indices.size()) - first, p.material});
    }
    if (m.materials.empty()) m.materials.assign(1, Material{});
    if (m.primitives.empty()) m.primitives.push_back({0, 0, 0});
    computeNormals(m);
    return m;
}

}  // namespace arlight::io
