#pragma once
// Ray-traced ambient occlusion with Embree: the ground truth the surfel methods are measured against.
//
// At each surfel (welded vertex; its area-weighted normal), rays leave a point lifted 1e-3 disc radii off
// the surface (the same lift Occlusion's exact near-field term uses) in cosine-weighted directions, so the
// hit fraction estimates 1 - accessibility with the cosine weight of diffuse irradiance. Directions come
// from a randomly shifted R2 low-discrepancy sequence (progressive), mapped through Malley's method. Both
// faces of every triangle block rays. Each surfel draws rays in batches until the binomial standard error
// sqrt(p (1 - p) / N), an upper bound for this stratified estimator, is below `targetError`, or a fixed
// count when `rays` is set.

#include <cstdint>
#include <functional>
#include <glm/vec4.hpp>
#include <limits>
#include <span>
#include <vector>

#include "arlight/ao/Surfels.h"

namespace arlight::ao {

struct RayTraceSettings {
    int rays = 0;                ///< fixed rays per surfel; 0 = adaptive (targetError)
    float targetError = 0.005f;  ///< adaptive: stop when the binomial standard error is below this
    int minRays = 1024, maxRays = 16384;
    float maxDistance = std::numeric_limits<float>::infinity();  ///< occluders beyond this do not count
    std::uint32_t seed = 1;
    /// Optional: `bins` regions of directions and the region of each direction (world, unit: an index in
    /// [0, bins)). The result then counts, per receiver, the share of its rays that fall in each region and
    /// the share that fall in it blocked: with cosine-weighted rays, the region's part of the receiver's
    /// cosine-weighted sky, seen and hidden, so that the occlusion can be weighed by any environment's
    /// light afterwards without casting again (render's ground). With bins, every receiver casts the same
    /// directions about its normal (one sequence shift), so that neighbouring receivers' counts change
    /// smoothly as an occluder's outline crosses a region.
    int bins = 0;
    std::function<int(const glm::vec3&)> binOf;
    /// Optional: keep where each receiver's rays first meet a front face (RayTraceResult::hits), so that
    /// the light the surfaces send back along the same rays can be gathered afterwards, for any radiosity,
    /// without casting again (bounceFromHits; render's ground). The rays then find the nearest hit
    /// instead of any.
    bool recordHits = false;
};

/// A ray's first meeting with a triangle's front face: the triangle (Surfels::triangles, a third of the
/// index) and Embree's barycentrics there (the second and third corners' weights).
struct RayHit {
    std::uint32_t triangle = 0;
    float u = 0.0f, v = 0.0f;
};

struct RayTraceResult {
    std::vector<float> accessibility;  ///< per surfel, in [0, 1]
    std::vector<int> rays;             ///< rays cast per surfel
    float maxStandardError = 0.0f;     ///< largest binomial standard error over the surfels
    double totalRays = 0.0;
    /// With RayTraceSettings::bins: per receiver (receiver-major), the share of its rays in each region,
    /// and the share in each region that was blocked.
    std::vector<float> binned, binnedBlocked;
    /// With RayTraceSettings::recordHits: the front-face hits, receiver-major; receiver i's are
    /// hits[hitStart[i] .. hitStart[i + 1]) (hitStart has one entry more than there are receivers).
    std::vector<RayHit> hits;
    std::vector<std::size_t> hitStart;
};

/// The light `radiosity` (per surfel) sends a receiver along its recorded rays: the mean over its rays
/// (RayTraceResult::rays) of the radiosity at each front-face hit, interpolated from the triangle's corners;
/// what rayTracedBounceAt gives for the same rays. Per receiver of `traced` (cast with recordHits); throws
/// Error on a size mismatch or a result without hits recorded.
std::vector<glm::vec3> bounceFromHits(const Surfels& surfels, const RayTraceResult& traced,
                                      std::span<const glm::vec3> radiosity);

/// Where surfel i's rays leave: its position lifted 1e-3 disc radii along its normal.
glm::vec3 rayOrigin(const Surfels& surfels, std::size_t i);

/// Ray-traced accessibility of every surfel against the surfels' own triangles.
RayTraceResult rayTracedAccessibility(const Surfels& surfels, const RayTraceSettings& settings = {});

/// Ray-traced accessibility of other receivers (points with normals, such as a ground under the mesh,
/// lifted 1e-5 along the normal) against the surfels' triangles: how much of each point's sky the mesh
/// hides. All 1 when the mesh has no triangles; throws Error on a count mismatch or bad settings.
RayTraceResult rayTracedAccessibilityAt(const Surfels& occluders, std::span<const glm::vec3> points,
                                        std::span<const glm::vec3> normals,
                                        const RayTraceSettings& settings = {});

/// The ray-traced reference of one bounce (Interreflection.h): at each surfel, `rays` cosine-weighted rays
/// (an R2 sequence shifted per surfel) from the point RayTraced lifts; where one first meets a triangle's
/// front face, the radiosity there, interpolated from the triangle's corners (surfel values, Embree's
/// barycentrics); a back face or the sky gives 0. The mean over the rays is the irradiance the surfaces
/// bounce onto the surfel, in the units of `radiosity` (E = integral of B / pi cos over the hemisphere).
/// Throws Error on a size mismatch or a ray count below 1.
std::vector<glm::vec3> rayTracedBounce(const Surfels& surfels, std::span<const glm::vec3> radiosity, int rays,
                                       std::uint32_t seed = 1);

/// The same at other receivers (points with unit normals, such as a ground under the mesh; rays leave each
/// point as given): what the mesh's front faces bounce onto them (Interreflection.h bounceAt's reference).
std::vector<glm::vec3> rayTracedBounceAt(const Surfels& surfels, std::span<const glm::vec3> radiosity,
                                         std::span<const glm::vec3> points,
                                         std::span<const glm::vec3> normals, int rays,
                                         std::uint32_t seed = 1);

/// 1 where the ray from points[k] along the unit dirs[k] meets none of the surfels' triangles, else 0
/// (Embree's occlusion ray; both faces block). Throws Error on a size mismatch.
std::vector<float> rayTracedVisibility(const Surfels& surfels, std::span<const glm::vec3> points,
                                       std::span<const glm::vec3> dirs);

/// Per receiver (points, already lifted off their surface, with unit normals), the mean over `directions`
/// (unit, world) of max(0, n . d) where the ray along d meets the surfels' triangles (both faces block).
/// For directions that are equal shares of a light's power (sh::Light::shape), that is the share of the
/// light's power the surfels hide from the receiver: its irradiance hidden, over the power. `bound`
/// (optional; centre xyz, radius w) holds every triangle: rays that pass outside it are not cast. All 0
/// without triangles or directions; throws Error on a count mismatch.
std::vector<float> rayTracedHiddenShare(const Surfels& surfels, std::span<const glm::vec3> points,
                                        std::span<const glm::vec3> normals,
                                        std::span<const glm::vec3> directions,
                                        const glm::vec4* bound = nullptr);

}  // namespace arlight::ao
