#pragma once
// The tree walk of the occlusion's first pass, recorded so that the passes after it replay it: the second
// occlusion pass and the interreflection's bounces use the same receivers, tree, opening and blend, so the
// same nodes and surfels with the same weights; only the emitters' values (accessibility, radiosity)
// change. Receivers go in groups of kLanes consecutive in tree order, one to a SIMD lane.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace arlight::ao {

/// Receivers walked together, one to a SIMD lane.
inline constexpr int kLanes = 32;
/// One value per lane of a group.
struct Lanes {
    alignas(32) float v[kLanes];
};

/// What Occlusion's first pass met in the tree, per group of receivers (group g: tree-order slots
/// [g kLanes, g kLanes + kLanes)): every node used whole and every surfel of an opened leaf that some lane
/// uses, with each lane's shadow term (the occlusion's far-field model) and front-face form factor (the
/// interreflection's gather), both times that lane's walk weight (0 for a lane that does not use it, for
/// a receiver's own surfel, and for the spare lanes of the last group).
struct Interactions {
    struct Group {
        std::vector<std::uint32_t> nodes, surfels;
        std::vector<Lanes> nodeShadow, nodeGather, surfelShadow, surfelGather;
    };
    std::vector<Group> groups;
    std::size_t surfelCount = 0;  ///< 0: nothing recorded
    float opening = 0.0f, blendBand = 0.0f;
    /// Whether it holds the walk for `surfelCount` surfels with this opening and blend band.
    bool matches(std::size_t surfels, float open, float band) const {
        return surfelCount == surfels && surfels > 0 && opening == open && blendBand == band;
    }
};

}  // namespace arlight::ao
