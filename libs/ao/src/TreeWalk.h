#pragma once
// The walk of Bunnell's disc hierarchy that the occlusion and the interreflection share: a node is used
// whole beyond `opening` of its radii from the receiver, blended with its children over the band
// (opening to opening * (1 + blendBand), a smoothstep, so that moving geometry never pops), its surfels one
// by one at the leaves. The blend is carried as a weight on the stack. Receivers close in tree order walk
// it together, one to a SIMD lane.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>

#include "arlight/ao/Interactions.h"
#include "arlight/ao/SurfelTree.h"
#include "arlight/core/Parallel.h"

namespace arlight::ao {

inline float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

/// The receivers of a group: points and unit normals.
struct LaneReceivers {
    Lanes x, y, z, nx, ny, nz;
};

/// Lane l of a group: the receiver at p with normal n (weight 1; `used` false: a spare lane, weight 0).
inline void setLane(LaneReceivers& r, Lanes& weight, int l, glm::vec3 p, glm::vec3 n, bool used) {
    r.x.v[l] = p.x, r.y.v[l] = p.y, r.z.v[l] = p.z;
    r.nx.v[l] = n.x, r.ny.v[l] = n.y, r.nz.v[l] = n.z;
    weight.v[l] = used ? 1.0f : 0.0f;
}

/// Calls body(first, count) for the groups of kLanes consecutive receivers of [0, n) (the last one
/// shorter), on every thread.
template <class F>
void forEachGroup(std::int64_t n, F&& body, std::int64_t minGroups = 2) {
    parallelFor((n + kLanes - 1) / kLanes,
                [&](std::int64_t g) {
                    body(g * kLanes, static_cast<int>(std::min<std::int64_t>(kLanes, n - g * kLanes)));
                },
                minGroups);
}

/// max(x, 0) without a branch: GCC does not if-convert std::clamp in a lane loop, and a branch stops it
/// from vectorising.
inline float positivePart(float x) {
    return 0.5f * (x + std::fabs(x));
}

/// The walk for a group of receivers at once (x, y, z: their points; `weight`: 1 for a receiver, 0 for an
/// unused lane). whole(node, w) is called for each node some lane uses whole and leaf(surfel, w) for each
/// surfel of a leaf some lane opens, with every lane's weight: what that receiver's own walk would give
/// the node or surfel, 0 where its walk would not reach it. The weights sum to 1 along every path. The
/// per-node work is done for kLanes receivers at once (vectorised, where the caller is built for AVX2),
/// and receivers close in tree order visit nearly the same nodes.
template <class Whole, class Leaf>
[[gnu::always_inline]] inline void walkTreeLanes(const SurfelTree& tree, const Lanes& x, const Lanes& y,
                                                 const Lanes& z, const Lanes& weight, float opening,
                                                 float blendBand, Whole&& whole, Leaf&& leaf) {
    struct Item {
        std::uint32_t node;
        Lanes weight;
    };
    const auto& nodes = tree.nodes();
    const auto& order = tree.order();
    Item stack[128];
    int top = 0;
    if (!nodes.empty()) stack[top++] = {0, weight};
    const float band = 1.0f + blendBand;
    while (top > 0) {
        const Item it = stack[--top];
        const TreeNode& nd = nodes[it.node];
        const float open = opening * nd.radius, range = open * band - open;
        // sw = smoothstep(open, open * band, dist), 0 up to open; a zero band: a step (a steep ramp). The
        // lane loop has no branch and no select, so that GCC vectorises it (it does not if-convert
        // floating-point work under a condition, which may trap): before, the walk ran a lane at a time.
        const float invRange = range > 0.0f ? 1.0f / range : 1e20f;
        Lanes used, child;
        float anyUsed = 0.0f, anyChild = 0.0f;
#pragma omp simd reduction(+ : anyUsed, anyChild)
        for (int l = 0; l < kLanes; ++l) {
            const float dx = nd.px - x.v[l], dy = nd.py - y.v[l], dz = nd.pz - z.v[l];
            const float dist = std::sqrt(dx * dx + dy * dy + dz * dz);
            const float t = 1.0f - positivePart(1.0f - positivePart((dist - open) * invRange));
            const float sw = t * t * (3.0f - 2.0f * t);
            used.v[l] = it.weight.v[l] * sw;
            child.v[l] = it.weight.v[l] - used.v[l];  // (the weight times 1 - sw)
            anyUsed += used.v[l];
            anyChild += child.v[l];
        }
        if (anyUsed > 0.0f) whole(nd, used);
        if (!(anyChild > 0.0f)) continue;
        if (nd.count > 0) {
            for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k) leaf(order[k], child);
        } else {
            stack[top++] = {nd.right, child};
            stack[top++] = {it.node + 1, child};
        }
    }
}

/// Lane l's view of an emitter at e with normal nE: the squared distance (plus 1e-20: never 0) and the
/// cosines at the emitter (nE . v) and at the receiver (n_l . v) of the unit vector v from the receiver to
/// the emitter, unclamped.
[[gnu::always_inline]] inline void laneGeometry(const LaneReceivers& r, int l, glm::vec3 e, glm::vec3 nE,
                                                float& d2, float& cosE, float& cosR) {
    const float dx = e.x - r.x.v[l], dy = e.y - r.y.v[l], dz = e.z - r.z.v[l];
    d2 = dx * dx + dy * dy + dz * dz + 1e-20f;
    const float inv = 1.0f / std::sqrt(d2);
    cosE = (nE.x * dx + nE.y * dy + nE.z * dz) * inv;
    cosR = (r.nx.v[l] * dx + r.ny.v[l] * dy + r.nz.v[l] * dz) * inv;
}

/// f[l] = w[l] times the cosine-weighted disc form factor A (sat(nE . v) + spread) sat(n_l . v) / (pi r^2 +
/// A) of the emitter (centre e, normal nE, area) on lane l's receiver (ShadowTerm.h: discFormFactor,
/// branch-free; nE no longer than 1; spread: a tree node's nodeSpread, 0 for a surfel).
[[gnu::always_inline]] inline void discFormFactorLanes(const LaneReceivers& r, glm::vec3 e, glm::vec3 nE,
                                                       float area, float spread, const Lanes& w, Lanes& f) {
    constexpr float pi = 3.14159265358979f;
#pragma omp simd
    for (int l = 0; l < kLanes; ++l) {
        float d2, cosE, cosR;
        laneGeometry(r, l, e, nE, d2, cosE, cosR);
        f.v[l] = w.v[l] * area * (positivePart(cosE) + spread) * positivePart(cosR) / (pi * d2 + area);
    }
}

}  // namespace arlight::ao
