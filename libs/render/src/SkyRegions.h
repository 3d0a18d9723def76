#pragma once
// SkyRegions: the regions of directions in which ray-traced occlusion is counted (ao::RayTraceSettings::
// bins), and the residual environment's mean light in each, so that an occlusion counted once can be
// weighed by any sky (a new probe, a rotation) without casting again: the share of a receiver's irradiance
// from the sky that an occluder hides is its blocked rays' light over its rays' light, region by region.
// The ground's occlusion by the object and the object's own (AoOptions::rays) are weighed this way.

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "arlight/ao/RayTraced.h"
#include "arlight/envmap/EnvMap.h"

namespace arlight::render {

class SkyRegions {
  public:
    /// Equal-area cells: kColumns in azimuth by kRows in height (world +Y up).
    static constexpr int kColumns = 16, kRows = 8, kCount = kColumns * kRows;
    /// The region of a unit world direction, in [0, kCount).
    static int of(const glm::vec3& worldDirection);
    /// Ray-trace settings that count the rays in these regions.
    static void countIn(ao::RayTraceSettings& settings);
    /// Each region's mean luminance of `residual` (`toEnv`: world direction -> its direction; 8 x 8
    /// equal-area samples a region), or none (nullptr: every direction weighs the same).
    void set(const envmap::EnvMap* residual, const glm::mat3& toEnv);
    bool weighed() const { return !mLight.empty(); }
    /// One receiver's accessibility from its kCount shares of rays, seen and blocked (RayTraceResult::
    /// binned, binnedBlocked): 1 - the blocked rays' light over all its rays' light; `uniform` (its
    /// unweighed accessibility) without a sky, or where its rays see no light.
    float accessibility(std::span<const float> seen, std::span<const float> blocked, float uniform) const;

  private:
    std::vector<float> mLight;  // per region, its mean luminance (empty: uniform)
};

}  // namespace arlight::render
