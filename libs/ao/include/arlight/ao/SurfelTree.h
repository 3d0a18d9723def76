#pragma once
// SurfelTree: a bounding hierarchy of surfel discs for O(n log n) occlusion (Bunnell's hierarchy).
// Each node is itself a disc: the summed area, the area-weighted position and the area-weighted mean
// normal of the surfels below it (not renormalised: its length drops below 1 where the children disagree,
// which lowers the node's shadow accordingly), and a radius bounding the children's discs.
//
// Built by median splits on the longest axis of the centroid bounds, stored in depth-first preorder
// (left child = index + 1), so a refit is one backward sweep. `build` once per topology, `refit` every
// frame the mesh moves.

#include <cstdint>
#include <span>
#include <vector>

#include "arlight/ao/Surfels.h"

namespace arlight::ao {

/// One node, laid out as the GPU reads it (std430: three vec4 and a uvec4).
struct TreeNode {
    float px, py, pz, area;    ///< area-weighted centre; summed area
    float nx, ny, nz, radius;  ///< area-weighted mean normal; bounding radius of the children's discs
    float accessibility;       ///< area-weighted mean accessibility of the last pass
    float discMax;             ///< the largest disc radius of the node's surfels (the near search's bound)
    float pad1, pad2;
    std::uint32_t first, count;  ///< leaf: surfel range [first, first + count) in order(); inner: count 0
    std::uint32_t right, skip;   ///< inner: right child; both: next node after this subtree
};

class SurfelTree {
  public:
    /// Builds the hierarchy over the surfels with at most `leafSize` surfels per leaf (>= 1).
    void build(const Surfels& surfels, int leafSize = 8);
    /// Recomputes every node's disc and radius from the surfels' current positions, normals and areas.
    void refit(const Surfels& surfels);
    /// Sets every node's accessibility to 1 (the first pass: no emitter is shadowed yet).
    void resetAccessibility();
    /// Sets every node's accessibility to the area-weighted mean of its surfels' (indexed by surfel).
    void refitAccessibility(const Surfels& surfels, std::span<const float> accessibility);

    /// Nodes in depth-first preorder; node 0 is the root (empty tree: no nodes).
    const std::vector<TreeNode>& nodes() const { return mNodes; }
    /// Surfel indices in tree order (leaves refer to ranges of it).
    const std::vector<std::uint32_t>& order() const { return mOrder; }
    /// Inner nodes grouped by depth, deepest group last, for level-by-level refits on the GPU.
    const std::vector<std::vector<std::uint32_t>>& innerLevels() const { return mInnerLevels; }
    /// Number of surfels the tree was built for.
    std::size_t surfelCount() const { return mOrder.size(); }

  private:
    std::uint32_t buildRange(const Surfels& s, std::uint32_t begin, std::uint32_t end, int leafSize,
                             int depth);
    std::vector<TreeNode> mNodes;
    std::vector<std::uint32_t> mOrder;
    std::vector<std::vector<std::uint32_t>> mInnerLevels;
};

}  // namespace arlight::ao
