// MikkTSpace for triangle lists (io/Tangents.h). The steps and their order follow the reference
// implementation's (mikktspace.c, zlib licence, by Morten S. Mikkelsen), in float arithmetic as it does, so
// that a normal map baked against it decodes here without seams; the code is arlight's own. Quads, which
// the reference splits itself, never reach here: meshes are triangles.
#include "arlight/io/Tangents.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/geometric.hpp>
#include <tuple>
#include <unordered_map>

namespace arlight::io {

namespace {

bool notZero(float x) {
    return std::fabs(x) > FLT_MIN;
}
bool notZero(const glm::vec3& v) {
    return notZero(v.x) || notZero(v.y) || notZero(v.z);
}
glm::vec3 normalizeIfNotZero(const glm::vec3& v) {
    return notZero(v) ? v / std::sqrt(glm::dot(v, v)) : v;
}
// The part of v in the plane orthogonal to unit n, normalised.
glm::vec3 projectOnPlane(const glm::vec3& v, const glm::vec3& n) {
    return normalizeIfNotZero(v - glm::dot(n, v) * n);
}

// One corner's welding key: position, normal, uv, each float compared by value (so -0 equals 0).
struct CornerKey {
    std::array<float, 8> v;
    bool operator==(const CornerKey& o) const { return v == o.v; }
};
struct CornerKeyHash {
    std::size_t operator()(const CornerKey& k) const {
        std::size_t h = 1469598103934665603ull;
        for (float f : k.v) {
            std::uint32_t bits;
            std::memcpy(&bits, &f, 4);
            h = (h ^ bits) * 1099511628211ull;
        }
        return h;
    }
};

// 40 bytes: a million-triangle mesh's table is 40 MB.
struct Triangle {
    glm::vec3 os{0.0f}, ot{0.0f};              // normalised derivatives along u and v, signed by orientation
    std::array<int, 3> neighbour{-1, -1, -1};  // across edge k (corners k, k + 1)
    bool orientPreserving = false;
    bool groupWithAny = true;   // no area in texture space: joins a group, adds nothing to it
    std::uint8_t assigned = 0;  // bit k: corner k belongs to a group
};
static_assert(sizeof(Triangle) == 40);

struct Group {
    int vertex = 0;  // the welded vertex it is at
    bool orientPreserving = false;
    std::size_t begin = 0, end = 0;  // its triangles: Problem::groupTriangles[begin, end) while it is built
};

// The problem: the vertices, the corners (welded), the good triangles and their derivatives.
struct Problem {
    std::span<const glm::vec3> positions, normals;  // per vertex
    std::vector<glm::vec2> uvs;                     // per vertex, v up
    std::span<const std::uint32_t> indices;         // corner -> vertex
    std::vector<int> welded;                        // corner -> representative corner
    std::size_t corners() const { return indices.size(); }
    const glm::vec3& P(int c) const { return positions[indices[static_cast<std::size_t>(c)]]; }
    const glm::vec3& N(int c) const { return normals[indices[static_cast<std::size_t>(c)]]; }
    const glm::vec2& U(int c) const { return uvs[indices[static_cast<std::size_t>(c)]]; }
    std::vector<int> good;            // the triangles with area in position, in order
    std::vector<Triangle> tris;       // per good triangle
    std::vector<int> groupTriangles;  // the triangles of the group being built
    std::span<const int> trianglesOf(const Group& g) const {
        return std::span<const int>(groupTriangles).subspan(g.begin, g.end - g.begin);
    }
    int corner(int goodTri, int k) const { return welded[3 * good[static_cast<std::size_t>(goodTri)] + k]; }
};

// Step 1: corners with equal position, normal and uv are one vertex, represented by the first such corner
// (the corners of one mesh vertex are equal by construction; distinct vertices may be too).
void weld(Problem& p) {
    std::unordered_map<CornerKey, int, CornerKeyHash> classOf;
    std::vector<int> vertexClass(p.positions.size());
    for (std::size_t v = 0; v < p.positions.size(); ++v) {
        const glm::vec3 &x = p.positions[v], &n = p.normals[v];
        const glm::vec2& t = p.uvs[v];
        const CornerKey key{
            {x.x + 0.0f, x.y + 0.0f, x.z + 0.0f, n.x + 0.0f, n.y + 0.0f, n.z + 0.0f, t.x + 0.0f, t.y + 0.0f}};
        vertexClass[v] = classOf.emplace(key, static_cast<int>(classOf.size())).first->second;
    }
    std::vector<int> firstCorner(classOf.size(), -1);
    p.welded.resize(p.corners());
    for (std::size_t c = 0; c < p.corners(); ++c) {
        int& first = firstCorner[static_cast<std::size_t>(vertexClass[p.indices[c]])];
        if (first < 0) first = static_cast<int>(c);
        p.welded[c] = first;
    }
}

// Step 2: each good triangle's derivatives (the reference's equations 18 and 19) and orientation.
void initTriangles(Problem& p) {
    const std::size_t triangles = p.corners() / 3;
    for (std::size_t t = 0; t < triangles; ++t) {
        const glm::vec3 &a = p.P(p.welded[3 * t]), &b = p.P(p.welded[3 * t + 1]),
                        &c = p.P(p.welded[3 * t + 2]);
        if (!(a == b || a == c || b == c)) p.good.push_back(static_cast<int>(t));
    }
    p.tris.resize(p.good.size());
    for (std::size_t f = 0; f < p.good.size(); ++f) {
        const int i0 = p.corner(static_cast<int>(f), 0), i1 = p.corner(static_cast<int>(f), 1),
                  i2 = p.corner(static_cast<int>(f), 2);
        const glm::vec2 t21 = p.U(i1) - p.U(i0), t31 = p.U(i2) - p.U(i0);
        const glm::vec3 d1 = p.P(i1) - p.P(i0), d2 = p.P(i2) - p.P(i0);
        const float signedArea = t21.x * t31.y - t21.y * t31.x;
        const glm::vec3 os = t31.y * d1 - t21.y * d2, ot = -t31.x * d1 + t21.x * d2;
        Triangle& tri = p.tris[f];
        tri.orientPreserving = signedArea > 0.0f;
        if (!notZero(signedArea)) continue;
        const float absArea = std::fabs(signedArea), lenOs = glm::length(os), lenOt = glm::length(ot);
        const float sign = tri.orientPreserving ? 1.0f : -1.0f;
        if (notZero(lenOs)) tri.os = (sign / lenOs) * os;
        if (notZero(lenOt)) tri.ot = (sign / lenOt) * ot;
        // (The reference keeps these magnitudes for its full tangent space; only their being zero matters.)
        if (notZero(lenOs / absArea) && notZero(lenOt / absArea)) tri.groupWithAny = false;
    }
}

// The edge number of the unordered pair {a, b} in triangle f, and its direction there.
std::tuple<int, int, int> edgeOf(const Problem& p, int f, int a, int b) {
    const int c0 = p.corner(f, 0), c1 = p.corner(f, 1), c2 = p.corner(f, 2);
    if (c0 == a || c0 == b) {
        if (c1 == a || c1 == b) return {0, c0, c1};
        return {2, c2, c0};
    }
    return {1, c1, c2};
}

// Triangles sharing an edge in opposite directions are neighbours; the edges are taken in the order of
// their (smaller vertex, larger vertex, triangle), so an edge of three or more triangles pairs as in the
// reference.
void findNeighbours(Problem& p) {
    std::vector<std::array<int, 3>> edges;
    edges.reserve(3 * p.tris.size());
    for (int f = 0; f < static_cast<int>(p.tris.size()); ++f)
        for (int k = 0; k < 3; ++k) {
            const int a = p.corner(f, k), b = p.corner(f, (k + 1) % 3);
            edges.push_back({std::min(a, b), std::max(a, b), f});
        }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size(); ++i) {
        const auto [lo, hi, f] = edges[i];
        const auto [edgeA, fromA, toA] = edgeOf(p, f, lo, hi);
        if (p.tris[static_cast<std::size_t>(f)].neighbour[static_cast<std::size_t>(edgeA)] != -1) continue;
        for (std::size_t j = i + 1; j < edges.size() && edges[j][0] == lo && edges[j][1] == hi; ++j) {
            const int t = edges[j][2];
            const auto [edgeB, fromB, toB] = edgeOf(p, t, lo, hi);
            if (fromB == toA && toB == fromA &&
                p.tris[static_cast<std::size_t>(t)].neighbour[static_cast<std::size_t>(edgeB)] == -1) {
                p.tris[static_cast<std::size_t>(f)].neighbour[static_cast<std::size_t>(edgeA)] = t;
                p.tris[static_cast<std::size_t>(t)].neighbour[static_cast<std::size_t>(edgeB)] = f;
                break;
            }
        }
    }
}

int cornerOfVertex(const Problem& p, int f, int vertex) {
    for (int k = 0; k < 3; ++k)
        if (p.corner(f, k) == vertex) return k;
    return -1;
}

// Step 3: grows a group from triangle `start` through the two edges at the group's vertex, in the depth-
// first order of the reference's recursion (an explicit stack: a fan of a million triangles around one
// vertex must not overflow the call stack). The first group to reach a triangle without texture area
// decides its orientation, the one order dependency the reference has.
void growGroup(Problem& p, const Group& group, int start) {
    std::vector<int> stack{start};
    while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        Triangle& tri = p.tris[static_cast<std::size_t>(f)];
        const int k = cornerOfVertex(p, f, group.vertex);
        if (k < 0 || (tri.assigned >> k & 1)) continue;
        if (tri.groupWithAny && tri.assigned == 0) tri.orientPreserving = group.orientPreserving;
        if (tri.orientPreserving != group.orientPreserving) continue;
        p.groupTriangles.push_back(f);
        tri.assigned = static_cast<std::uint8_t>(tri.assigned | 1 << k);
        const int left = tri.neighbour[static_cast<std::size_t>(k)],
                  right = tri.neighbour[static_cast<std::size_t>((k + 2) % 3)];
        if (right >= 0) stack.push_back(right);
        if (left >= 0) stack.push_back(left);
    }
}

// A subgroup's tangent: its triangles' tangents on the vertex's tangent plane, weighted by their angle
// at the vertex.
glm::vec3 evalTangent(const Problem& p, const std::vector<int>& members, int vertex) {
    glm::vec3 sum(0.0f);
    for (const int f : members) {
        const Triangle& tri = p.tris[static_cast<std::size_t>(f)];
        if (tri.groupWithAny) continue;
        const int k = cornerOfVertex(p, f, vertex);
        const glm::vec3 n = p.N(vertex);
        const glm::vec3 os = projectOnPlane(tri.os, n);
        const glm::vec3 p0 = p.P(p.corner(f, (k + 2) % 3)), p1 = p.P(vertex),
                        p2 = p.P(p.corner(f, (k + 1) % 3));
        const glm::vec3 v1 = projectOnPlane(p0 - p1, n), v2 = projectOnPlane(p2 - p1, n);
        const float angle = std::acos(std::clamp(glm::dot(v1, v2), -1.0f, 1.0f));
        sum += angle * os;
    }
    return normalizeIfNotZero(sum);
}

// The tangents of each group's corners. A group splits into subgroups of triangles whose tangents lie
// within the reference's default angular threshold (180 degrees: all of them, unless exactly opposite).
void groupTangents(const Problem& p, const Group& group, std::vector<glm::vec4>& out) {
    const float thresholdCos = -1.0f;  // cos(180 degrees) in float, as the reference computes it
    {
        const glm::vec3 n = p.N(group.vertex);
        std::vector<std::pair<std::vector<int>, glm::vec3>> subgroups;
        for (const int f : p.trianglesOf(group)) {
            const Triangle& tf = p.tris[static_cast<std::size_t>(f)];
            const glm::vec3 os = projectOnPlane(tf.os, n), ot = projectOnPlane(tf.ot, n);
            std::vector<int> members;
            for (const int t : p.trianglesOf(group)) {
                const Triangle& tt = p.tris[static_cast<std::size_t>(t)];
                const bool similar = glm::dot(os, projectOnPlane(tt.os, n)) > thresholdCos &&
                                     glm::dot(ot, projectOnPlane(tt.ot, n)) > thresholdCos;
                if (tf.groupWithAny || tt.groupWithAny || t == f || similar) members.push_back(t);
            }
            std::sort(members.begin(), members.end());
            auto it = std::find_if(subgroups.begin(), subgroups.end(),
                                   [&](const auto& s) { return s.first == members; });
            if (it == subgroups.end()) {
                const glm::vec3 tangent = evalTangent(p, members, group.vertex);
                subgroups.emplace_back(std::move(members), tangent);
                it = subgroups.end() - 1;
            }
            const int k = cornerOfVertex(p, f, group.vertex);
            out[static_cast<std::size_t>(3 * p.good[static_cast<std::size_t>(f)] + k)] =
                glm::vec4(it->second, group.orientPreserving ? 1.0f : -1.0f);
        }
    }
}

// Step 3 for every corner: each group is grown and its tangents are set before the next (the same result
// as building every group first, as the reference does: a group's tangents depend only on its own
// triangles, and growing later groups changes none of theirs), so that only one group is held at a time.
void buildGroups(Problem& p, std::vector<glm::vec4>& out) {
    for (int f = 0; f < static_cast<int>(p.tris.size()); ++f)
        for (int k = 0; k < 3; ++k) {
            const Triangle& tri = p.tris[static_cast<std::size_t>(f)];
            if (tri.groupWithAny || (tri.assigned >> k & 1)) continue;
            Group group{p.corner(f, k), tri.orientPreserving, 0, 0};
            p.groupTriangles.clear();
            growGroup(p, group, f);
            group.end = p.groupTriangles.size();
            groupTangents(p, group, out);
        }
}

// Step 4: a corner of a triangle without area takes the tangent of the first good corner at its vertex.
void degenerateCorners(const Problem& p, std::vector<glm::vec4>& out) {
    std::unordered_map<int, std::size_t> firstGood;
    for (std::size_t f = 0; f < p.good.size(); ++f)
        for (int k = 0; k < 3; ++k)
            firstGood.emplace(p.corner(static_cast<int>(f), k), 3 * static_cast<std::size_t>(p.good[f]) + k);
    std::vector<bool> isGood(p.corners() / 3, false);
    for (const int t : p.good) isGood[static_cast<std::size_t>(t)] = true;
    for (std::size_t c = 0; c < p.corners(); ++c) {
        if (isGood[c / 3]) continue;
        const auto it = firstGood.find(p.welded[c]);
        if (it != firstGood.end()) out[c] = out[it->second];
    }
}

}  // namespace

std::vector<glm::vec4> mikkTSpaceCorners(std::span<const glm::vec3> positions,
                                         std::span<const glm::vec3> normals, std::span<const glm::vec2> uvs,
                                         std::span<const std::uint32_t> indices) {
    Problem p;
    p.positions = positions;
    p.normals = normals;
    p.indices = indices;
    p.uvs.reserve(uvs.size());
    for (const glm::vec2& t : uvs) p.uvs.emplace_back(t.x, 1.0f - t.y);
    weld(p);
    initTriangles(p);
    findNeighbours(p);
    // A corner no group reaches (a triangle without texture area, alone) keeps the reference's default.
    std::vector<glm::vec4> out(indices.size(), glm::vec4(1.0f, 0.0f, 0.0f, -1.0f));
    buildGroups(p, out);
    degenerateCorners(p, out);
    return out;
}

void generateTangents(Mesh& mesh, std::span<const std::size_t> primitives) {
    mesh.tangents.resize(mesh.positions.size(), glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    for (const std::size_t pi : primitives) {
        const Primitive prim = mesh.primitives.at(pi);
        const Material& material = mesh.materials.at(static_cast<std::size_t>(prim.material));
        const bool second = material.normalTexture.texCoord == 1 && mesh.uvs1.size() == mesh.positions.size();
        const std::vector<glm::vec2>& set = second ? mesh.uvs1 : mesh.uvs;
        const std::vector<glm::vec4> corners = mikkTSpaceCorners(
            mesh.positions, mesh.normals, set,
            std::span<const std::uint32_t>(mesh.indices).subspan(prim.firstIndex, prim.indexCount));
        // The first corner at a vertex sets its tangent; a corner with another tangent gets a copy of it.
        std::vector<char> seen(mesh.positions.size(), 0);
        std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> copies;
        for (std::uint32_t c = 0; c < prim.indexCount; ++c) {
            std::uint32_t& index = mesh.indices[prim.firstIndex + c];
            if (!seen[index]) {
                seen[index] = 1;
                mesh.tangents[index] = corners[c];
                continue;
            }
            if (mesh.tangents[index] == corners[c]) continue;
            std::vector<std::uint32_t>& versions = copies[index];
            const auto same = std::find_if(versions.begin(), versions.end(),
                                           [&](std::uint32_t v) { return mesh.tangents[v] == corners[c]; });
            if (same != versions.end()) {
                index = *same;
                continue;
            }
            const std::uint32_t copy = mesh.duplicateVertex(index);
            mesh.tangents[copy] = corners[c];
            versions.push_back(copy);
            index = copy;
        }
    }
}

}  // namespace arlight::io
