#include "arlight/ao/Surfels.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <string>
#include <unordered_map>

#include "arlight/core/Error.h"

namespace arlight::ao {

namespace {

struct CellKey {
    std::int64_t x, y, z;
    bool operator==(const CellKey&) const = default;
};

struct CellHash {
    std::size_t operator()(const CellKey& k) const {
        std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
        h ^= static_cast<std::uint64_t>(k.y) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
        h ^= static_cast<std::uint64_t>(k.z) + 0x8CB92BA72F3D8DD7ull + (h << 6) + (h >> 2);
        return static_cast<std::size_t>(h);
    }
};

}  // namespace

Surfels::Surfels(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                 std::span<const float> triangleOpacity) {
    if (indices.size() % 3 != 0)
        throw Error("mesh: index count " + std::to_string(indices.size()) + " is not a multiple of 3");
    if (!triangleOpacity.empty() && triangleOpacity.size() != indices.size() / 3)
        throw Error("mesh: " + std::to_string(triangleOpacity.size()) + " triangle opacities for " +
                    std::to_string(indices.size() / 3) + " triangles");
    for (std::uint32_t i : indices)
        if (i >= positions.size())
            throw Error("mesh: index " + std::to_string(i) + " is out of range (" +
                        std::to_string(positions.size()) + " vertices)");

    // Weld vertices closer than WELD_TOLERANCE times the bounding-box diagonal (seams written with
    // rounding differences still weld), through a hash grid of that cell size and its 27 neighbours.
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const glm::vec3& p : positions) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error("mesh: a vertex position is not finite");
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const float eps = positions.empty() ? 0.0f : std::max(WELD_TOLERANCE * glm::length(hi - lo), 1e-30f);
    std::unordered_map<CellKey, std::vector<std::uint32_t>, CellHash> grid;
    grid.reserve(positions.size());
    mVertexToSurfel.resize(positions.size());
    for (std::size_t v = 0; v < positions.size(); ++v) {
        const glm::vec3 p = positions[v];
        const glm::vec3 q = (p - lo) / eps;
        const CellKey key{static_cast<std::int64_t>(std::floor(q.x)),
                          static_cast<std::int64_t>(std::floor(q.y)),
                          static_cast<std::int64_t>(std::floor(q.z))};
        std::uint32_t found = UINT32_MAX;
        for (int dx = -1; dx <= 1 && found == UINT32_MAX; ++dx)
            for (int dy = -1; dy <= 1 && found == UINT32_MAX; ++dy)
                for (int dz = -1; dz <= 1 && found == UINT32_MAX; ++dz) {
                    auto it = grid.find({key.x + dx, key.y + dy, key.z + dz});
                    if (it == grid.end()) continue;
                    for (std::uint32_t sIdx : it->second)
                        if (glm::length(positions[mSurfelToVertex[sIdx]] - p) <= eps) {
                            found = sIdx;
                            break;
                        }
                }
        if (found == UINT32_MAX) {
            found = static_cast<std::uint32_t>(mSurfelToVertex.size());
            mSurfelToVertex.push_back(static_cast<std::uint32_t>(v));
            grid[key].push_back(found);
        }
        mVertexToSurfel[v] = found;
    }

    // Welded triangles without repeated corners.
    const std::size_t n = mSurfelToVertex.size();
    for (std::size_t t = 0; t < indices.size(); t += 3) {
        std::uint32_t a = mVertexToSurfel[indices[t]], b = mVertexToSurfel[indices[t + 1]],
                      c = mVertexToSurfel[indices[t + 2]];
        if (a == b || b == c || a == c) continue;
        mTriangles.insert(mTriangles.end(), {a, b, c});
        const float o = triangleOpacity.empty() ? 1.0f : triangleOpacity[t / 3];
        mTriangleOpacity.push_back(std::isfinite(o) ? std::clamp(o, 0.0f, 1.0f) : 1.0f);
    }

    // Surfel -> adjacent triangles (CSR).
    mAdjOffsets.assign(n + 1, 0);
    for (std::uint32_t s : mTriangles) ++mAdjOffsets[s + 1];
    for (std::size_t s = 0; s < n; ++s) mAdjOffsets[s + 1] += mAdjOffsets[s];
    mAdjTriangles.resize(mTriangles.size());
    std::vector<std::uint32_t> fill(mAdjOffsets.begin(), mAdjOffsets.end() - 1);
    for (std::size_t k = 0; k < mTriangles.size(); ++k)
        mAdjTriangles[fill[mTriangles[k]]++] = static_cast<std::uint32_t>(k / 3);

    for (auto* a : {&mPx, &mPy, &mPz, &mNx, &mNy, &mNz, &mArea}) a->resize(n);
    update(positions);
}

void Surfels::update(std::span<const glm::vec3> positions) {
    if (positions.size() != mVertexToSurfel.size())
        throw Error("mesh: " + std::to_string(positions.size()) + " vertices given to surfels built for " +
                    std::to_string(mVertexToSurfel.size()));
    const std::size_t n = size();
    std::vector<glm::vec3> normal(n, glm::vec3(0.0f));
    std::vector<glm::vec3> pos(n);
    for (std::size_t s = 0; s < n; ++s) pos[s] = positions[mSurfelToVertex[s]];
    std::fill(mArea.begin(), mArea.end(), 0.0f);

    // Each triangle gives a third of its area to each corner and its area-weighted normal.
    for (std::size_t t = 0; t < mTriangles.size(); t += 3) {
        const std::uint32_t a = mTriangles[t], b = mTriangles[t + 1], c = mTriangles[t + 2];
        const glm::vec3 cross = glm::cross(pos[b] - pos[a], pos[c] - pos[a]);  // |cross| = 2 * area
        const float area = 0.5f * glm::length(cross);
        if (!(area > 0.0f) || !std::isfinite(area)) continue;
        for (std::uint32_t s : {a, b, c}) {
            mArea[s] += mTriangleOpacity[t / 3] * area / 3.0f;
            normal[s] += 0.5f * cross;
        }
    }
    for (std::size_t s = 0; s < n; ++s) {
        const float len = glm::length(normal[s]);
        const glm::vec3 nn = len > 0.0f && std::isfinite(len) ? normal[s] / len : glm::vec3(0, 1, 0);
        mPx[s] = pos[s].x, mPy[s] = pos[s].y, mPz[s] = pos[s].z;
        mNx[s] = nn.x, mNy[s] = nn.y, mNz[s] = nn.z;
    }
}

std::vector<float> Surfels::toVertices(std::span<const float> perSurfel) const {
    std::vector<float> out(mVertexToSurfel.size());
    for (std::size_t v = 0; v < out.size(); ++v) out[v] = perSurfel[mVertexToSurfel[v]];
    return out;
}

}  // namespace arlight::ao
