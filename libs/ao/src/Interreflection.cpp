#include "arlight/ao/Interreflection.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <string>

#include "TreeWalk.h"
#include "arlight/ao/ShadowTerm.h"
#include "arlight/core/Error.h"
#include "arlight/core/Parallel.h"

namespace arlight::ao {

namespace {

constexpr float PI_F = 3.14159265358979f;

// Each node's area-weighted mean of a per-surfel value (one backward sweep of the preorder).
std::vector<glm::vec3> nodeMeans(const Surfels& s, const SurfelTree& tree, std::span<const glm::vec3> v) {
    const auto& nodes = tree.nodes();
    const auto& order = tree.order();
    std::vector<glm::vec3> mean(nodes.size(), glm::vec3(0.0f));
    for (std::size_t k = nodes.size(); k-- > 0;) {
        const TreeNode& n = nodes[k];
        glm::vec3 sum(0.0f);
        float a = 0.0f;
        if (n.count > 0) {
            for (std::uint32_t q = n.first; q < n.first + n.count; ++q) {
                sum += s.area()[order[q]] * v[order[q]];
                a += s.area()[order[q]];
            }
        } else {
            sum = nodes[k + 1].area * mean[k + 1] + nodes[n.right].area * mean[n.right];
            a = nodes[k + 1].area + nodes[n.right].area;
        }
        mean[k] = a > 0.0f ? sum / a : glm::vec3(0.0f);
    }
    return mean;
}

// What the surfels' radiosity `b` (node means `nodeB`) gives a receiver at p with normal n, surfel
// `self` excluded (none: any value past the end), whose hemisphere is `blocked` hidden (the header's
// formula).
glm::vec3 gatherAt(const Surfels& s, const SurfelTree& tree, const std::vector<glm::vec3>& nodeB,
                   std::span<const glm::vec3> b, glm::vec3 p, glm::vec3 n, std::uint32_t self, float blocked,
                   const InterreflectionSettings& st) {
    const auto& nodes = tree.nodes();
    glm::vec3 sum(0.0f);
    float form = 0.0f;
    // The emitter's front faces the receiver: its normal negated in the occlusion's back-face term.
    walkTree(
        tree, p, st.opening, st.blendBand,
        [&](const TreeNode& nd, glm::vec3 d, float w) {
            const float f = w * discFormFactor(d, -glm::vec3(nd.nx, nd.ny, nd.nz), nd.area, n);
            sum += f * nodeB[static_cast<std::size_t>(&nd - nodes.data())];
            form += f;
        },
        [&](std::uint32_t j, float w) {
            if (j == self) return;
            const float f = w * discFormFactor(s.position(j) - p, -s.normal(j), s.area()[j], n);
            sum += f * b[j];
            form += f;
        });
    return sum * std::min(std::clamp(blocked, 0.0f, 1.0f) / std::max(form, 1e-12f), kMaxBounceScale);
}

// One bounce onto the surfels themselves.
std::vector<glm::vec3> gather(const Surfels& s, const SurfelTree& tree, std::span<const float> acc,
                              std::span<const glm::vec3> b, const InterreflectionSettings& st) {
    const std::vector<glm::vec3> nodeB = nodeMeans(s, tree, b);
    std::vector<glm::vec3> out(s.size(), glm::vec3(0.0f));
    parallelFor(
        static_cast<std::int64_t>(s.size()),
        [&](std::int64_t slot) {
            const std::uint32_t i = tree.order()[static_cast<std::size_t>(slot)];
            out[i] = gatherAt(s, tree, nodeB, b, s.position(i), s.normal(i), i, 1.0f - acc[i], st);
        },
        16);
    return out;
}

}  // namespace

void validate(const InterreflectionSettings& st) {
    if (st.bounces < 1 || st.bounces > 2)
        throw Error("interreflection: bounces must be 1 or 2 (got " + std::to_string(st.bounces) + ")");
    if (!(st.opening > 1.0f) || !std::isfinite(st.opening))
        throw Error("interreflection: tree opening distance must be a finite number above 1 (in node radii)");
    if (!(st.blendBand >= 0.0f) || !std::isfinite(st.blendBand))
        throw Error("interreflection: tree blend band must be >= 0");
}

std::vector<glm::vec3> bounceIrradiance(const Surfels& s, const SurfelTree& tree, std::span<const float> acc,
                                        std::span<const glm::vec3> direct, std::span<const glm::vec3> albedo,
                                        const InterreflectionSettings& st) {
    validate(st);
    const std::size_t n = s.size();
    if (acc.size() != n || direct.size() != n || albedo.size() != n)
        throw Error("interreflection: one accessibility, direct irradiance and albedo per surfel (" +
                    std::to_string(n) + ")");
    if (tree.surfelCount() != n) throw Error("interreflection: the tree was built for another mesh");
    std::vector<glm::vec3> bounce(n, glm::vec3(0.0f)), radiosity(n);
    for (int k = 0; k < st.bounces; ++k) {
        for (std::size_t i = 0; i < n; ++i) radiosity[i] = albedo[i] * (direct[i] + bounce[i]);
        bounce = gather(s, tree, acc, radiosity, st);
    }
    return bounce;
}

std::vector<glm::vec3> bounceAt(const Surfels& s, const SurfelTree& tree,
                                std::span<const glm::vec3> radiosity, std::span<const glm::vec3> points,
                                std::span<const glm::vec3> normals, std::span<const float> accessibility,
                                const InterreflectionSettings& st) {
    validate(st);
    if (radiosity.size() != s.size()) throw Error("interreflection: one radiosity per surfel");
    if (normals.size() != points.size() || accessibility.size() != points.size())
        throw Error("interreflection: one normal and accessibility per receiver point");
    if (tree.surfelCount() != s.size()) throw Error("interreflection: the tree was built for another mesh");
    std::vector<glm::vec3> out(points.size(), glm::vec3(0.0f));
    if (s.empty()) return out;
    const std::vector<glm::vec3> nodeB = nodeMeans(s, tree, radiosity);
    const auto none = static_cast<std::uint32_t>(s.size());
    parallelFor(
        static_cast<std::int64_t>(points.size()),
        [&](std::int64_t k) {
            const auto i = static_cast<std::size_t>(k);
            out[i] = gatherAt(s, tree, nodeB, radiosity, points[i], glm::normalize(normals[i]), none,
                              1.0f - accessibility[i], st);
        },
        64);
    return out;
}

float discVisibilityFrom(const Surfels& s, const SurfelTree& tree, glm::vec3 o, glm::vec3 dir,
                         std::uint32_t skip) {
    constexpr float kGrow = 1.41421356f;
    const auto& nodes = tree.nodes();
    const auto& order = tree.order();
    std::uint32_t stack[128];
    int top = 0;
    if (!nodes.empty()) stack[top++] = 0;
    while (top > 0) {
        const TreeNode& nd = nodes[stack[--top]];
        // The ray against the node's bounding sphere (grown like the discs).
        const glm::vec3 c = glm::vec3(nd.px, nd.py, nd.pz) - o;
        const float along = glm::dot(c, dir), r = kGrow * nd.radius;
        if (along < -r || glm::dot(c, c) - along * along > r * r) continue;
        if (nd.count == 0) {
            stack[top++] = nd.right;
            stack[top++] = static_cast<std::uint32_t>(&nd - nodes.data()) + 1;
            continue;
        }
        for (std::uint32_t q = nd.first; q < nd.first + nd.count; ++q) {
            const std::uint32_t j = order[q];
            if (j == skip) continue;
            const glm::vec3 nj = s.normal(j), d = s.position(j) - o;
            const float den = glm::dot(nj, dir);
            if (std::fabs(den) < 1e-8f) continue;
            const float t = glm::dot(nj, d) / den;
            if (!(t > 0.0f)) continue;
            const glm::vec3 hit = t * dir - d;
            const float rj = kGrow * std::sqrt(s.area()[j] / PI_F);
            if (glm::dot(hit, hit) < rj * rj) return 0.0f;
        }
    }
    return 1.0f;
}

float discVisibility(const Surfels& s, const SurfelTree& tree, std::uint32_t i, glm::vec3 dir) {
    const glm::vec3 n = s.normal(i);
    if (!(glm::dot(n, dir) > 0.0f)) return 0.0f;
    const float ownRadius = std::sqrt(s.area()[i] / PI_F);
    return discVisibilityFrom(s, tree, s.position(i) + 0.5f * ownRadius * n, dir, i);
}

std::vector<glm::vec3> irradianceFromDiscs(const Surfels& s, std::span<const float> accessibility,
                                           const DiscEmitters& e) {
    if (accessibility.size() != s.size()) throw Error("interreflection: one accessibility per surfel");
    const std::size_t m = e.positions.size();
    if (e.normals.size() != m || e.areas.size() != m || e.radiosity.size() != m)
        throw Error("interreflection: one normal, area and radiosity per emitter disc");
    std::vector<glm::vec3> out(s.size(), glm::vec3(0.0f));
    if (m == 0) return out;
    parallelFor(
        static_cast<std::int64_t>(s.size()),
        [&](std::int64_t k) {
            const auto i = static_cast<std::uint32_t>(k);
            const glm::vec3 p = s.position(i), n = s.normal(i);
            glm::vec3 sum(0.0f);
            for (std::size_t j = 0; j < m; ++j) {
                const glm::vec3 d = p - e.positions[j];  // emitter -> receiver
                const float r2 = glm::dot(d, d);
                const float cosE = glm::dot(e.normals[j], d), cosR = -glm::dot(n, d);
                if (!(cosE > 0.0f) || !(cosR > 0.0f) || !(r2 > 0.0f)) continue;
                // F = A cos_e cos_r / (pi r^2 + A), the cosines as dot products over r.
                sum += e.radiosity[j] * (e.areas[j] * cosE * cosR / (r2 * (PI_F * r2 + e.areas[j])));
            }
            out[i] = accessibility[i] * sum;
        },
        16);
    return out;
}

}  // namespace arlight::ao
