#include "arlight/io/Mesh.h"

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

std::uint32_t Mesh::duplicateVertex(std::uint32_t v) {
    const auto copy = [&](auto& attribute) {
        if (attribute.size() == positions.size()) attribute.push_back(attribute[v]);
    };
    const std::uint32_t index = static_cast<std::uint32_t>(positions.size());
    copy(normals), copy(uvs), copy(tangents), copy(uvs1), copy(colors);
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
