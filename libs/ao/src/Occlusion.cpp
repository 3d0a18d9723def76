#include "arlight/ao/Occlusion.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <glm/geometric.hpp>

#include "TreeWalk.h"
#include "arlight/ao/ShadowTerm.h"
#include "arlight/core/Error.h"
#include "arlight/core/Parallel.h"

namespace arlight::ao {

namespace {

constexpr float PI_F = 3.14159265358979f;

// What the receiver (p, n) needs for the near-field triangle term: its point lifted off the surface by a
// small fraction of its own disc radius, so that triangles through p are seen from just above them, as
// the ray-traced reference sees them.
// `side` is +1 when back faces block (Bunnell) and -1 when front faces do; it multiplies emitter normals.
struct Receiver {
    glm::vec3 p, n, lifted;
    std::uint32_t index;
    float side;
};

Receiver makeReceiver(const Surfels& s, std::uint32_t i, EmitterSide side) {
    const glm::vec3 p = s.position(i), n = s.normal(i);
    const float lift = 1e-3f * std::sqrt(std::max(s.area()[i], 1e-12f) / PI_F);
    return {p, n, p + lift * n, i, side == EmitterSide::Back ? 1.0f : -1.0f};
}

// Triangle model: how much of emitter j's disc is replaced by its exact triangles, 1 within nearDistance
// disc radii, 0 beyond 1.5 times that, smooth between (and 1 for the receiver's own triangles).
float nearWeight(const Surfels& s, std::uint32_t j, const Receiver& r, float nearDistance) {
    if (j == r.index) return 1.0f;
    const float radius = std::sqrt(s.area()[j] / PI_F);
    const float dist = glm::length(s.position(j) - r.p);
    if (!(dist < 1.5f * nearDistance * radius)) return 0.0f;
    return 1.0f - smoothstep(nearDistance, 1.5f * nearDistance, dist / radius);
}

// The triangle model's near field of one receiver, for every pass: for each near emitter j (weight w_j),
// w_j * (exact_j - disc_j) * A(j), exact_j being a third of the form factors of j's triangles. Each
// triangle's form factor is computed once, for all its near corners together. `near` lists the near
// emitters (found by the caller), the receiver's own surfel included: every surfel of weight above 0, so a
// triangle's corner outside it weighs 0. `weightOf` (one entry per surfel, all 0) holds the near
// emitters' weights while the receiver is built, each computed once (a corner is shared by about six
// triangles), and is all 0 again on return.
void buildNearField(const Surfels& s, const Receiver& r, const Settings& st,
                    const std::vector<std::uint32_t>& near, std::vector<float>& weightOf,
                    detail::NearField& out) {
    const auto& off = s.adjacencyOffsets();
    const auto& tris = s.triangles();
    out.discs.clear();
    out.triangles.clear();
    for (std::uint32_t j : near) weightOf[j] = nearWeight(s, j, r, st.nearDistance);
    for (std::uint32_t j : near) {
        const float w = weightOf[j];
        if (!(w > 0.0f)) continue;
        if (j != r.index)
            out.discs.push_back(
                {j, w * discFormFactor(s.position(j) - r.p, r.side * s.normal(j), s.area()[j], r.n)});
        for (std::uint32_t k = off[j]; k < off[j + 1]; ++k) {
            const std::uint32_t t = s.adjacentTriangles()[k] * 3;
            detail::NearField::Triangle tri{{tris[t], tris[t + 1], tris[t + 2]}, {}, 0.0f};
            bool first = true;
            for (int q = 0; q < 3; ++q) {
                tri.weight[q] = weightOf[tri.corner[q]];
                // Computed by the near corner of smallest index only.
                if (tri.weight[q] > 0.0f && tri.corner[q] < j) first = false;
            }
            if (!first) continue;
            // Front faces block when side = -1: the same triangle with the opposite winding.
            const glm::vec3 a = s.position(tri.corner[0]), b = s.position(tri.corner[r.side > 0.0f ? 1 : 2]),
                            c = s.position(tri.corner[r.side > 0.0f ? 2 : 1]);
            tri.term = triangleFormFactor(r.lifted, r.n, a, b, c) / 3.0f * s.triangleOpacity()[t / 3];
            if (tri.term > 0.0f) out.triangles.push_back(tri);
        }
    }
    for (std::uint32_t j : near) weightOf[j] = 0.0f;
}

// Sum over all emitters of the disc term times the emitter's accessibility, branch-free so that it
// vectorises: structure of arrays, an OpenMP SIMD reduction (-fopenmp-simd: no OpenMP runtime), sqrt
// without errno, and an AVX2 clone chosen at load time where the CPU has it. The cosines are dot
// products of unit vectors, so only their lower clamp is needed; Bunnell's min(4 cos_R, 1) is written
// as 1 - max(1 - max(4 cos_R, 0), 0).
__attribute__((target_clones("avx2", "default"))) float pairsSum(
    bool bunnell, std::size_t n, const float* __restrict px, const float* __restrict py,
    const float* __restrict pz, const float* __restrict nx, const float* __restrict ny,
    const float* __restrict nz, const float* __restrict ar, const float* __restrict acc, float rx, float ry,
    float rz, float rnx, float rny, float rnz, float side) {
    float sum = 0.0f;
    if (bunnell) {
#pragma omp simd reduction(+ : sum)
        for (std::size_t j = 0; j < n; ++j) {
            const float dx = px[j] - rx, dy = py[j] - ry, dz = pz[j] - rz;
            const float d2 = dx * dx + dy * dy + dz * dz + 1e-20f;
            const float inv = 1.0f / std::sqrt(d2);
            const float cosE = positivePart(side * (nx[j] * dx + ny[j] * dy + nz[j] * dz) * inv);
            const float cosR = (rnx * dx + rny * dy + rnz * dz) * inv;
            const float solid = 1.0f - 1.0f / std::sqrt(ar[j] / (PI_F * d2) + 1.0f);
            sum += solid * cosE * (1.0f - positivePart(1.0f - positivePart(4.0f * cosR))) * acc[j];
        }
    } else {
#pragma omp simd reduction(+ : sum)
        for (std::size_t j = 0; j < n; ++j) {
            const float dx = px[j] - rx, dy = py[j] - ry, dz = pz[j] - rz;
            const float d2 = dx * dx + dy * dy + dz * dz + 1e-20f;
            const float inv = 1.0f / std::sqrt(d2);
            const float cosE = positivePart(side * (nx[j] * dx + ny[j] * dy + nz[j] * dz) * inv);
            const float cosR = positivePart((rnx * dx + rny * dy + rnz * dz) * inv);
            sum += ar[j] * cosE * cosR / (PI_F * d2 + ar[j]) * acc[j];
        }
    }
    return sum;
}

}  // namespace

void validate(const Settings& s) {
    if (s.passes < 1 || s.passes > 3)
        throw Error("ao: passes must be 1, 2 or 3 (got " + std::to_string(s.passes) + ")");
    if (!(s.opening > 1.0f) || !std::isfinite(s.opening))
        throw Error("ao: tree opening distance must be a finite number above 1 (in node radii)");
    if (!(s.blendBand >= 0.0f) || !std::isfinite(s.blendBand))
        throw Error("ao: tree blend band must be >= 0");
    if (!(s.nearDistance >= 0.0f) || !std::isfinite(s.nearDistance))
        throw Error("ao: near distance must be >= 0 (in disc radii)");
    if (s.leafSize < 1 || s.leafSize > 64) throw Error("ao: leaf size must be between 1 and 64");
}

float blendPasses(float previous, float last, PassBlend mode) {
    switch (mode) {
        case PassBlend::Last:
            return last;
        case PassBlend::Average:
            return 0.5f * (previous + last);
        case PassBlend::Weighted:
            return 0.4f * previous + 0.6f * last;
        case PassBlend::MinMax:
            return 0.7f * std::min(previous, last) + 0.3f * std::max(previous, last);
    }
    return last;
}

using settings::nameOf;

Method parseMethod(const std::string& t) {
    return settings::parseName(methodNames(), t, "method", "ao: ");
}
ShadowModel parseShadowModel(const std::string& t) {
    return settings::parseName(shadowModelNames(), t, "shadow model", "ao: ");
}
PassBlend parsePassBlend(const std::string& t) {
    return settings::parseName(passBlendNames(), t, "pass blend", "ao: ");
}
EmitterSide parseEmitterSide(const std::string& t) {
    return settings::parseName(emitterSideNames(), t, "emitter side", "ao: ");
}
const char* toString(Method m) {
    return nameOf(methodNames(), m);
}
const char* toString(ShadowModel m) {
    return nameOf(shadowModelNames(), m);
}
const char* toString(PassBlend m) {
    return nameOf(passBlendNames(), m);
}
const char* toString(EmitterSide m) {
    return nameOf(emitterSideNames(), m);
}

namespace {

// The triangle model's near emitters of a group of receivers (tree-order slots [first, first + count)),
// each receiver's list in near[its surfel]: the surfels j with nearWeight > 0 (nearer than `reach` of their
// disc radii), found through the tree. A node is skipped when every lane is farther from its centre than
// its radius plus `reach` of its largest disc radius, so none of its surfels can be near. (The node's
// radius standing for the disc's, (reach + 1) node radii, tested 3.7 times as many nodes on Suzanne.)
__attribute__((target_clones("avx2", "default"))) void findNearLanes(
    const Surfels& s, const SurfelTree& tree, std::int64_t first, int count, float nearDistance,
    std::vector<std::vector<std::uint32_t>>& near) {
    const auto& nodes = tree.nodes();
    const auto& order = tree.order();
    Lanes x, y, z;
    std::uint32_t index[kLanes];
    for (int l = 0; l < kLanes; ++l) {
        index[l] = order[static_cast<std::size_t>(first + std::min(l, count - 1))];
        x.v[l] = s.px()[index[l]], y.v[l] = s.py()[index[l]], z.v[l] = s.pz()[index[l]];
    }
    for (int l = 0; l < count; ++l) near[index[l]].clear();
    std::uint32_t stack[128];
    int top = 0;
    if (!nodes.empty()) stack[top++] = 0;
    const float reach = 1.5f * nearDistance;
    // (Squared distances against squared limits, and an integer reduction: the sum of floats the test
    // was reduced by ran lane by lane.)
    const float reach2 = reach * reach / PI_F;
    while (top > 0) {
        const std::uint32_t k = stack[--top];
        const TreeNode& nd = nodes[k];
        const float nodeLimit = nd.radius + reach * nd.discMax, nodeLimit2 = nodeLimit * nodeLimit;
        std::uint32_t anyNear = 0;
#pragma omp simd reduction(| : anyNear)
        for (int l = 0; l < kLanes; ++l) {
            const float dx = nd.px - x.v[l], dy = nd.py - y.v[l], dz = nd.pz - z.v[l];
            anyNear |= static_cast<std::uint32_t>(dx * dx + dy * dy + dz * dz < nodeLimit2);
        }
        if (anyNear == 0) continue;
        if (nd.count == 0) {
            stack[top++] = nd.right;
            stack[top++] = k + 1;
            continue;
        }
        for (std::uint32_t q = nd.first; q < nd.first + nd.count; ++q) {
            const std::uint32_t j = order[q];
            const float limit2 = reach2 * s.area()[j];  // nearWeight's: dist / radius < reach
            const float px = s.px()[j], py = s.py()[j], pz = s.pz()[j];
            // The lanes' tests side by side into a mask, then the lists of the lanes that pass, in lane
            // order.
            std::uint32_t pass[kLanes];
#pragma omp simd
            for (int l = 0; l < kLanes; ++l) {
                const float dx = px - x.v[l], dy = py - y.v[l], dz = pz - z.v[l];
                pass[l] = (j == index[l]) | (dx * dx + dy * dy + dz * dz < limit2);
            }
            static_assert(kLanes < 64, "the lanes' mask is 64 bits");
            std::uint64_t mask = 0;
            for (int l = 0; l < kLanes; ++l) mask |= static_cast<std::uint64_t>(pass[l]) << l;
            for (mask &= (std::uint64_t{1} << count) - 1u; mask != 0; mask &= mask - 1u)
                near[index[std::countr_zero(mask)]].push_back(j);
        }
    }
}

// Bunnell's disc shadow of one emitter (centre e, normal nE times the side, area; spread: a node's
// nodeSpread, 0 for a surfel) on each lane's receiver, times w: discShadow, branch-free (as pairsSum).
[[gnu::always_inline]] inline void bunnellLanes(const LaneReceivers& r, glm::vec3 e, glm::vec3 nE, float area,
                                                float spread, const Lanes& w, Lanes& f) {
#pragma omp simd
    for (int l = 0; l < kLanes; ++l) {
        float d2, cosE, cosR;
        laneGeometry(r, l, e, nE, d2, cosE, cosR);
        f.v[l] = w.v[l] * (1.0f - 1.0f / std::sqrt(area / (PI_F * d2) + 1.0f)) *
                 (positivePart(cosE) + spread) * (1.0f - positivePart(1.0f - positivePart(4.0f * cosR)));
    }
}

// The first pass's walk for one group of receivers (index: their surfels; spare lanes have weight 0),
// recorded into `rec` (Interactions.h) as it goes: each node or surfel some lane uses, with every lane's
// weighted far-field shadow term (discTerm of the model, emitter normals times `side`) and the gather's
// front-face form factor. `sum` gets each lane's occlusion with every emitter at accessibility 1 (the
// first pass's), which is the single receiver's walk's.
__attribute__((target_clones("avx2", "default"))) void recordGroup(
    const Surfels& s, const SurfelTree& tree, const LaneReceivers& r, const Lanes& weight,
    const std::uint32_t* index, float side, const Settings& st, Interactions::Group& rec, Lanes& sum) {
    rec.nodes.clear(), rec.surfels.clear();
    rec.nodeShadow.clear(), rec.nodeGather.clear(), rec.surfelShadow.clear(), rec.surfelGather.clear();
    for (float& v : sum.v) v = 0.0f;
    const auto& nodes = tree.nodes();
    // (A walk per model: a branch inside the lane loop stops the vectoriser. Every lambda is inlined: one
    // of its own would be built for the default target alone, not for each of target_clones', and the walk
    // would run at SSE width: 57% of the AO's time, measured.)
    const auto walk = [&]<bool Bunnell>() __attribute__((always_inline)) {
        // (spread: a node's nodeSpread for the shadow term, 0 for a surfel)
        const auto add = [&](glm::vec3 e, glm::vec3 n, float area, float spread, const Lanes& w,
                             std::vector<Lanes>& shadow, std::vector<Lanes>& gather)
            __attribute__((always_inline)) {
            Lanes fs, fg;
            if constexpr (Bunnell)
                bunnellLanes(r, e, side * n, area, spread, w, fs);
            else
                discFormFactorLanes(r, e, side * n, area, spread, w, fs);
            discFormFactorLanes(r, e, -n, area, 0.0f, w, fg);  // (the gather's: no spread; Interreflection.h)
#pragma omp simd
            for (int l = 0; l < kLanes; ++l) sum.v[l] += fs.v[l];
            shadow.push_back(fs);
            gather.push_back(fg);
        };
        walkTreeLanes(
            tree, r.x, r.y, r.z, weight, st.opening, st.blendBand,
            [&](const TreeNode& nd, const Lanes& w) __attribute__((always_inline)) {
                rec.nodes.push_back(static_cast<std::uint32_t>(&nd - nodes.data()));
                const glm::vec3 n(nd.nx, nd.ny, nd.nz);
                add(glm::vec3(nd.px, nd.py, nd.pz), n, nd.area, nodeSpread(n), w, rec.nodeShadow,
                    rec.nodeGather);
            },
            [&](std::uint32_t j, const Lanes& w) __attribute__((always_inline)) {
                Lanes wj;  // (a receiver's own surfel casts nothing on it)
#pragma omp simd
                for (int l = 0; l < kLanes; ++l) wj.v[l] = index[l] == j ? 0.0f : w.v[l];
                rec.surfels.push_back(j);
                add(s.position(j), s.normal(j), s.area()[j], 0.0f, wj, rec.surfelShadow, rec.surfelGather);
            });
    };
    if (st.shadow == ShadowModel::Bunnell)
        walk.template operator()<true>();
    else
        walk.template operator()<false>();
}

// A later pass of one group: the recorded shadow terms times the emitters' accessibility now (the nodes'
// refitted from the previous pass, the surfels' `acc`).
__attribute__((target_clones("avx2", "default"))) void replayGroup(const Interactions::Group& rec,
                                                                   const SurfelTree& tree, const float* acc,
                                                                   Lanes& sum) {
    for (float& v : sum.v) v = 0.0f;
    const auto add = [&](const Lanes& f, float a) {
#pragma omp simd
        for (int l = 0; l < kLanes; ++l) sum.v[l] += f.v[l] * a;
    };
    for (std::size_t k = 0; k < rec.nodes.size(); ++k)
        add(rec.nodeShadow[k], tree.nodes()[rec.nodes[k]].accessibility);
    for (std::size_t k = 0; k < rec.surfels.size(); ++k) add(rec.surfelShadow[k], acc[rec.surfels[k]]);
}

}  // namespace

Occlusion::Occlusion(const Settings& settings) {
    setSettings(settings);
}

void Occlusion::setSettings(const Settings& settings) {
    validate(settings);
    mSettings = settings;
}

// Receivers between two updates of the progress counter.
constexpr std::int64_t kProgressStep = 256;

double Occlusion::progress() const {
    return mTotal > 0
               ? static_cast<double>(mDone->load(std::memory_order_relaxed)) / static_cast<double>(mTotal)
               : 0.0;
}

const std::vector<float>& Occlusion::compute(const Surfels& s) {
    const std::size_t n = s.size();
    // The tree: the hierarchy for Method::Tree, and the index of near emitters for the triangle model.
    const bool needTree = mSettings.method == Method::Tree || mSettings.shadow == ShadowModel::Triangle;
    if (needTree) {
        if (mTreeBuiltFor != n || mTreeLeafSize != mSettings.leafSize || mTree.surfelCount() != n) {
            mTree.build(s, mSettings.leafSize);
            mTreeBuiltFor = n;
            mTreeLeafSize = mSettings.leafSize;
        } else {
            mTree.refit(s);
        }
    }
    // The triangle model's near emitters: geometry alone, found once for every pass, by groups of
    // receivers consecutive in tree order.
    if (mSettings.shadow == ShadowModel::Triangle) {
        mNear.resize(n);
        mNearField.resize(n);
        forEachGroup(static_cast<std::int64_t>(n), [&](std::int64_t first, int count) {
            thread_local std::vector<float> weightOf;  // (buildNearField: all 0 between receivers)
            if (weightOf.size() < n) weightOf.assign(n, 0.0f);
            findNearLanes(s, mTree, first, count, mSettings.nearDistance, mNear);
            for (int l = 0; l < count; ++l) {
                const std::uint32_t i = mTree.order()[static_cast<std::size_t>(first + l)];
                buildNearField(s, makeReceiver(s, i, mSettings.emitterSide), mSettings, mNear[i], weightOf,
                               mNearField[i]);
            }
        });
    }
    mPasses.assign(mSettings.passes, std::vector<float>(n));
    mDone->store(0, std::memory_order_relaxed);
    mTotal = static_cast<std::int64_t>(n) * mSettings.passes;
    for (int k = 0; k < mSettings.passes; ++k) {
        if (mSettings.method == Method::Tree) {
            if (k == 0)
                mTree.resetAccessibility();
            else
                mTree.refitAccessibility(s, mPasses[k - 1]);
        }
        pass(s, k > 0 ? &mPasses[k - 1] : nullptr, mPasses[k]);
    }
    mResult = mPasses.back();
    if (mSettings.passes > 1) {
        const auto& prev = mPasses[mSettings.passes - 2];
        for (std::size_t i = 0; i < n; ++i) mResult[i] = blendPasses(prev[i], mResult[i], mSettings.blend);
    }
    return mResult;
}

void Occlusion::pass(const Surfels& s, const std::vector<float>* previous, std::vector<float>& out) {
    const std::size_t n = s.size();
    std::vector<float> ones;
    if (!previous) {
        ones.assign(n, 1.0f);
        previous = &ones;
    }
    const float* acc = previous->data();
    const Settings st = mSettings;
    const float side = st.emitterSide == EmitterSide::Back ? 1.0f : -1.0f;
    const auto& order = mTree.order();
    if (st.method == Method::Pairs) {
        mInteractions.surfelCount = 0;
        const float *px = s.px().data(), *py = s.py().data(), *pz = s.pz().data();
        const float *nx = s.nx().data(), *ny = s.ny().data(), *nz = s.nz().data(), *ar = s.area().data();
        parallelForChunks(
            static_cast<std::int64_t>(n),
            [&](std::int64_t b, std::int64_t e) {
                for (std::int64_t i = b; i < e; ++i) {
                    // The vectorised all-pairs loop (the receiver's own surfel gives 0: its cos_R is 0).
                    float sum = pairsSum(st.shadow == ShadowModel::Bunnell, n, px, py, pz, nx, ny, nz, ar,
                                         acc, px[i], py[i], pz[i], nx[i], ny[i], nz[i], side);
                    if (st.shadow == ShadowModel::Triangle) {
                        const auto u = static_cast<std::uint32_t>(i);
                        sum += mNearField[u].correction(acc);
                    }
                    out[i] = std::clamp(1.0f - sum, 0.0f, 1.0f);
                    if ((i - b) % kProgressStep == kProgressStep - 1)
                        mDone->fetch_add(kProgressStep, std::memory_order_relaxed);
                }
                mDone->fetch_add((e - b) % kProgressStep, std::memory_order_relaxed);
            },
            16);
        return;
    }
    // The tree walked by groups of kLanes receivers consecutive in tree order (neighbours, which walk
    // alike: the group's walk visits little more than each one's), one receiver to a SIMD lane; walked on
    // the first pass, replayed on the others (Interactions.h).
    const bool first = previous == &ones;
    if (first) {
        mInteractions.groups.resize(static_cast<std::size_t>((n + kLanes - 1) / kLanes));
        mInteractions.surfelCount = n, mInteractions.opening = st.opening,
        mInteractions.blendBand = st.blendBand;
    }
    forEachGroup(static_cast<std::int64_t>(n), [&](std::int64_t start, int count) {
        Interactions::Group& rec = mInteractions.groups[static_cast<std::size_t>(start / kLanes)];
        Lanes sum;
        std::uint32_t index[kLanes];
        for (int l = 0; l < kLanes; ++l)  // (spare lanes repeat the last receiver)
            index[l] = order[static_cast<std::size_t>(start + std::min(l, count - 1))];
        if (first) {
            LaneReceivers lanes;
            Lanes weight;
            for (int l = 0; l < kLanes; ++l)
                setLane(lanes, weight, l, s.position(index[l]), s.normal(index[l]), l < count);
            recordGroup(s, mTree, lanes, weight, index, side, st, rec, sum);
        } else {
            replayGroup(rec, mTree, acc, sum);
        }
        for (int l = 0; l < count; ++l) {
            const std::uint32_t i = index[l];
            float total = sum.v[l];
            if (st.shadow == ShadowModel::Triangle) total += mNearField[i].correction(acc);
            out[i] = std::clamp(1.0f - total, 0.0f, 1.0f);
        }
        mDone->fetch_add(count, std::memory_order_relaxed);
    });
}

std::vector<float> vertexAccessibility(std::span<const glm::vec3> positions,
                                       std::span<const std::uint32_t> indices, const Settings& settings) {
    const Surfels surfels(positions, indices);
    Occlusion occlusion(settings);
    return surfels.toVertices(occlusion.compute(surfels));
}

}  // namespace arlight::ao
