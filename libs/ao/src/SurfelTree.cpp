#include "arlight/ao/SurfelTree.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "arlight/core/Error.h"

namespace arlight::ao {

void SurfelTree::build(const Surfels& s, int leafSize) {
    if (leafSize < 1) throw Error("ao: leaf size must be at least 1");
    mNodes.clear();
    mInnerLevels.clear();
    mOrder.resize(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) mOrder[i] = static_cast<std::uint32_t>(i);
    if (!s.empty()) {
        mNodes.reserve(2 * s.size() / leafSize + 2);
        buildRange(s, 0, static_cast<std::uint32_t>(s.size()), leafSize, 0);
    }
    refit(s);
    resetAccessibility();
}

void SurfelTree::resetAccessibility() {
    for (TreeNode& n : mNodes) n.accessibility = 1.0f;
}

std::uint32_t SurfelTree::buildRange(const Surfels& s, std::uint32_t begin, std::uint32_t end, int leafSize,
                                     int depth) {
    const std::uint32_t index = static_cast<std::uint32_t>(mNodes.size());
    mNodes.push_back({});
    if (end - begin <= static_cast<std::uint32_t>(leafSize)) {
        mNodes[index].first = begin;
        mNodes[index].count = end - begin;
        mNodes[index].skip = index + 1;
        return index;
    }
    // Median split on the longest axis of the centroid bounds.
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (std::uint32_t k = begin; k < end; ++k) {
        const glm::vec3 p = s.position(mOrder[k]);
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const glm::vec3 extent = hi - lo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    const std::vector<float>& coord = axis == 0 ? s.px() : (axis == 1 ? s.py() : s.pz());
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(mOrder.begin() + begin, mOrder.begin() + mid, mOrder.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) { return coord[a] < coord[b]; });

    if (mInnerLevels.size() <= static_cast<std::size_t>(depth)) mInnerLevels.resize(depth + 1);
    mInnerLevels[depth].push_back(index);
    buildRange(s, begin, mid, leafSize, depth + 1);
    const std::uint32_t right = buildRange(s, mid, end, leafSize, depth + 1);
    mNodes[index].count = 0;
    mNodes[index].right = right;
    mNodes[index].skip = static_cast<std::uint32_t>(mNodes.size());
    return index;
}

void SurfelTree::refit(const Surfels& s) {
    if (s.size() != mOrder.size()) throw Error("ao: tree refit with a different surfel count");
    const auto& area = s.area();
    // Children follow their parent in preorder, so a backward sweep sees children first.
    for (std::size_t k = mNodes.size(); k-- > 0;) {
        TreeNode& n = mNodes[k];
        glm::vec3 p(0.0f), nrm(0.0f), centroid(0.0f);
        float a = 0.0f;
        if (n.count > 0) {
            for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
                const std::uint32_t j = mOrder[i];
                p += area[j] * s.position(j);
                nrm += area[j] * s.normal(j);
                centroid += s.position(j);
                a += area[j];
            }
            centroid /= static_cast<float>(n.count);
        } else {
            const TreeNode& l = mNodes[k + 1];
            const TreeNode& r = mNodes[n.right];
            const glm::vec3 lp(l.px, l.py, l.pz), rp(r.px, r.py, r.pz);
            p = l.area * lp + r.area * rp;
            nrm = l.area * glm::vec3(l.nx, l.ny, l.nz) + r.area * glm::vec3(r.nx, r.ny, r.nz);
            a = l.area + r.area;
            centroid = 0.5f * (lp + rp);
        }
        // A node without area still needs a centre for the bounds below.
        const glm::vec3 c = a > 0.0f ? p / a : centroid;
        const glm::vec3 mean = a > 0.0f ? nrm / a : glm::vec3(0.0f);
        float radius = 0.0f, discMax = 0.0f;
        if (n.count > 0) {
            for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
                const std::uint32_t j = mOrder[i];
                const float disc = std::sqrt(area[j] / 3.14159265f);
                radius = std::max(radius, glm::length(s.position(j) - c) + disc);
                discMax = std::max(discMax, disc);
            }
        } else {
            for (const TreeNode* ch : {&mNodes[k + 1], &mNodes[n.right]}) {
                radius = std::max(radius, glm::length(glm::vec3(ch->px, ch->py, ch->pz) - c) + ch->radius);
                discMax = std::max(discMax, ch->discMax);
            }
        }
        n.px = c.x, n.py = c.y, n.pz = c.z, n.area = a;
        n.nx = mean.x, n.ny = mean.y, n.nz = mean.z, n.radius = radius, n.discMax = discMax;
    }
}

void SurfelTree::refitAccessibility(const Surfels& s, std::span<const float> accessibility) {
    const auto& area = s.area();
    for (std::size_t k = mNodes.size(); k-- > 0;) {
        TreeNode& n = mNodes[k];
        float sum = 0.0f, a = 0.0f;
        if (n.count > 0) {
            for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
                sum += area[mOrder[i]] * accessibility[mOrder[i]];
                a += area[mOrder[i]];
            }
        } else {
            const TreeNode& l = mNodes[k + 1];
            const TreeNode& r = mNodes[n.right];
            sum = l.area * l.accessibility + r.area * r.accessibility;
            a = l.area + r.area;
        }
        n.accessibility = a > 0.0f ? sum / a : 1.0f;
    }
}

}  // namespace arlight::ao
