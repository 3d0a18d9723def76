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

// A group of receivers (TreeWalk.h: lanes) for the gather: each one's own surfel (`self`: none is any value
// past the end) and the part of its hemisphere hidden (`blocked`).
struct GatherGroup {
    LaneReceivers r;
    Lanes weight;
    std::uint32_t self[kLanes];
    float blocked[kLanes];
};

// A group's gathered light per channel, and its form factors' sum, lane by lane.
struct GatherSums {
    Lanes r{}, g{}, b{}, form{};
    [[gnu::always_inline]] void add(const Lanes& f, glm::vec3 v) {
#pragma omp simd
        for (int l = 0; l < kLanes; ++l) {
            r.v[l] += f.v[l] * v.x, g.v[l] += f.v[l] * v.y, b.v[l] += f.v[l] * v.z;
            form.v[l] += f.v[l];
        }
    }
    // The header's scale: the gathered light over the form factors' sum, times the blocked part.
    void result(const float* blocked, glm::vec3* out) const {
        for (int l = 0; l < kLanes; ++l)
            out[l] =
                glm::vec3(r.v[l], g.v[l], b.v[l]) *
                std::min(std::clamp(blocked[l], 0.0f, 1.0f) / std::max(form.v[l], 1e-12f), kMaxBounceScale);
    }
};

// What the surfels' radiosity `b` (node means `nodeB`) gives each receiver of the group (the header's
// formula), into out[0 .. kLanes).
__attribute__((target_clones("avx2", "default"))) void gatherLanes(
    const Surfels& s, const SurfelTree& tree, const std::vector<glm::vec3>& nodeB,
    std::span<const glm::vec3> b, const GatherGroup& g, const InterreflectionSettings& st, glm::vec3* out) {
    const auto& nodes = tree.nodes();
    GatherSums sums;
    // The emitter's front faces the receiver: its normal negated in the occlusion's back-face term.
    walkTreeLanes(
        tree, g.r.x, g.r.y, g.r.z, g.weight, st.opening, st.blendBand,
        [&](const TreeNode& nd, const Lanes& w) {
            Lanes f;  // (a node with its mean normal alone, no spread: Interreflection.h)
            discFormFactorLanes(g.r, glm::vec3(nd.px, nd.py, nd.pz), -glm::vec3(nd.nx, nd.ny, nd.nz), nd.area,
                                0.0f, w, f);
            sums.add(f, nodeB[static_cast<std::size_t>(&nd - nodes.data())]);
        },
        [&](std::uint32_t j, const Lanes& w) {
            Lanes wj, f;
#pragma omp simd
            for (int l = 0; l < kLanes; ++l) wj.v[l] = g.self[l] == j ? 0.0f : w.v[l];
            discFormFactorLanes(g.r, s.position(j), -s.normal(j), s.area()[j], 0.0f, wj, f);
            sums.add(f, b[j]);
        });
    sums.result(g.blocked, out);
}

// The gather for n receivers (point, normal, own surfel, hidden part of the hemisphere of receiver k:
// receiver(k, p, n, self, blocked)), grouped in their order, into out.
template <class Receiver>
void gatherAll(const Surfels& s, const SurfelTree& tree, const std::vector<glm::vec3>& nodeB,
               std::span<const glm::vec3> b, std::int64_t n, const InterreflectionSettings& st,
               Receiver&& receiver, std::span<glm::vec3> out) {
    forEachGroup(n, [&](std::int64_t first, int count) {
        GatherGroup g;
        std::size_t at[kLanes];
        for (int l = 0; l < kLanes; ++l) {
            glm::vec3 p, nr;
            at[l] = receiver(first + std::min(l, count - 1), p, nr, g.self[l], g.blocked[l]);
            setLane(g.r, g.weight, l, p, nr, l < count);
        }
        glm::vec3 result[kLanes];
        gatherLanes(s, tree, nodeB, b, g, st, result);
        for (int l = 0; l < count; ++l) out[at[l]] = result[l];
    });
}

// The gather of one group of receivers from the occlusion's recorded walk (Interactions.h): the recorded
// front-face form factors times the emitters' radiosity (the nodes' means `nodeB`, the surfels' `b`).
__attribute__((target_clones("avx2", "default"))) void replayGather(const Interactions::Group& rec,
                                                                    const std::vector<glm::vec3>& nodeB,
                                                                    std::span<const glm::vec3> b,
                                                                    const float* blocked, glm::vec3* out) {
    GatherSums sums;
    for (std::size_t k = 0; k < rec.nodes.size(); ++k) sums.add(rec.nodeGather[k], nodeB[rec.nodes[k]]);
    for (std::size_t k = 0; k < rec.surfels.size(); ++k) sums.add(rec.surfelGather[k], b[rec.surfels[k]]);
    sums.result(blocked, out);
}

// One bounce onto the surfels themselves (receivers in tree order: neighbours walk alike), from the
// occlusion's recorded walk where it matches.
std::vector<glm::vec3> gather(const Surfels& s, const SurfelTree& tree, std::span<const float> acc,
                              std::span<const glm::vec3> b, const InterreflectionSettings& st,
                              const Interactions* recorded) {
    const std::vector<glm::vec3> nodeB = nodeMeans(s, tree, b);
    std::vector<glm::vec3> out(s.size(), glm::vec3(0.0f));
    const auto n = static_cast<std::int64_t>(s.size());
    if (recorded && recorded->matches(s.size(), st.opening, st.blendBand)) {
        forEachGroup(n, [&](std::int64_t first, int count) {
            float blocked[kLanes];
            std::uint32_t index[kLanes];
            for (int l = 0; l < kLanes; ++l) {
                index[l] = tree.order()[static_cast<std::size_t>(first + std::min(l, count - 1))];
                blocked[l] = 1.0f - acc[index[l]];
            }
            glm::vec3 result[kLanes];
            replayGather(recorded->groups[static_cast<std::size_t>(first / kLanes)], nodeB, b, blocked,
                         result);
            for (int l = 0; l < count; ++l) out[index[l]] = result[l];
        });
        return out;
    }
    gatherAll(
        s, tree, nodeB, b, n, st,
        [&](std::int64_t slot, glm::vec3& p, glm::vec3& nr, std::uint32_t& self, float& blocked) {
            const std::uint32_t i = tree.order()[static_cast<std::size_t>(slot)];
            p = s.position(i), nr = s.normal(i), self = i, blocked = 1.0f - acc[i];
            return static_cast<std::size_t>(i);
        },
        out);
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
                                        const InterreflectionSettings& st, const Interactions* recorded) {
    validate(st);
    const std::size_t n = s.size();
    if (acc.size() != n || direct.size() != n || albedo.size() != n)
        throw Error("interreflection: one accessibility, direct irradiance and albedo per surfel (" +
                    std::to_string(n) + ")");
    if (tree.surfelCount() != n) throw Error("interreflection: the tree was built for another mesh");
    std::vector<glm::vec3> bounce(n, glm::vec3(0.0f)), radiosity(n);
    for (int k = 0; k < st.bounces; ++k) {
        for (std::size_t i = 0; i < n; ++i) radiosity[i] = albedo[i] * (direct[i] + bounce[i]);
        bounce = gather(s, tree, acc, radiosity, st, recorded);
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
    gatherAll(
        s, tree, nodeB, radiosity, static_cast<std::int64_t>(points.size()), st,
        [&](std::int64_t k, glm::vec3& p, glm::vec3& n, std::uint32_t& self, float& blocked) {
            const auto i = static_cast<std::size_t>(k);
            p = points[i], n = glm::normalize(normals[i]), self = none, blocked = 1.0f - accessibility[i];
            return i;
        },
        out);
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
