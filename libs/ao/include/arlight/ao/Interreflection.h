#pragma once
// Interreflection: the diffuse light an object bounces onto itself, carried by the surfels and the disc
// hierarchy of the ambient occlusion (Bunnell, GPU Gems 2, ch. 14, "indirect lighting": each element emits
// its reflected light from its front face, and the disc-to-point form factor carries it). CPU reference;
// GpuOcclusion::computeBounce runs the same on the GPU.
//
// One bounce: each surfel j emits the radiosity B_j = albedo_j * (E_direct,j + E_bounce,j of the bounce
// before), and receiver i gathers
//     S_i = sum_j F_ij B_j,   F_ij = A_j cos_j cos_i / (pi r^2 + A_j)   (the front of j facing i),
// through the tree (a node used whole is a disc of its area, mean normal and area-weighted mean radiosity).
// What the receiver sees of its own surface is the blocked part of its hemisphere, 1 - accessibility
// (cosine-weighted). The form factors of the front faces it sees do not add up to that: hidden ones count
// too where surfaces overlap as seen from i (more), and the discs leave gaps between them where the surface
// is seen at a grazing angle (less). So the gathered light is scaled to the blocked part:
//     E_bounce,i = S_i * min(1.5, (1 - accessibility_i) / sum_j F_ij),
// the blocked part of the hemisphere times the form-factor-weighted mean radiosity of the surfaces facing
// the receiver. The scale up is bounded at 1.5 because a mesh with openings (Suzanne's eyes) has blocked
// directions that meet back faces, which emit nothing; 1.5 is the least error against the ray-traced
// bounce on the shipped models (1: 19% on both; 1.25: 15% and 17%; 1.5: 14% and 17%). Inside a closed
// surface (accessibility 0) this is exact: E = B. Not modelled: which of two overlapping surfaces is in front
// (their mean is taken), and the near-field triangle correction of the occlusion (discs only). A node
// gathers with its mean normal alone, without the occlusion's spread (ShadowTerm.h nodeSpread). With the
// spread, the bounce onto the model was no closer to Embree's (8.0% against 7.7% of error on the bunny);
// the bounce onto a ground came closer (0.99x against 0.84x of Embree's on the bunny), but it lit the AR
// shadows past Cycles' on all four scenes, so some other part of the AR shadow errs the other way, and
// this one is left until that is found. docs/interreflection.md gives the measured error against a
// ray-traced bounce (Embree) and Cycles.
//
// The direct light of a surfel from a small bright source (an extracted light) needs that surfel's view
// of it: discVisibility casts a ray against the surfels' discs through the same tree.

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "arlight/ao/Interactions.h"
#include "arlight/ao/SurfelTree.h"
#include "arlight/ao/Surfels.h"

namespace arlight::ao {

/// The most the gathered light is scaled up to the blocked part of the hemisphere (above).
inline constexpr float kMaxBounceScale = 1.5f;

struct InterreflectionSettings {
    int bounces = 1;         ///< 1 or 2
    float opening = 2.0f;    ///< use a node whole beyond this many of its radii (> 1), as the AO's
    float blendBand = 0.5f;  ///< parent/children blend band, fraction of the opening distance
};

/// Throws Error naming the bad field unless the settings are valid.
void validate(const InterreflectionSettings& settings);

/// Per-surfel irradiance (the units of `direct`) that the surfels bounce onto each other. `tree` is built
/// and refitted for `surfels` (Occlusion::tree()); `accessibility`, `direct` (each surfel's irradiance
/// from the environment, its occlusion already applied) and `albedo` (diffuse, per channel in [0, 1]) are
/// per surfel. `recorded`: the occlusion's walk of that tree (Occlusion::interactions()), replayed instead
/// of walking the tree again where it was recorded for these surfels with this opening and blend band
/// (the same result, faster). Throws Error on a size mismatch or bad settings.
std::vector<glm::vec3> bounceIrradiance(const Surfels& surfels, const SurfelTree& tree,
                                        std::span<const float> accessibility,
                                        std::span<const glm::vec3> direct, std::span<const glm::vec3> albedo,
                                        const InterreflectionSettings& settings = {},
                                        const Interactions* recorded = nullptr);

/// What the surfels' `radiosity` gives other receivers (points with unit normals, such as a ground under
/// the model), each with its accessibility against the surfels (1 - the part of its hemisphere they hide):
/// the same gather and scale as bounceIrradiance, no surfel excluded. Throws Error on a size mismatch.
std::vector<glm::vec3> bounceAt(const Surfels& surfels, const SurfelTree& tree,
                                std::span<const glm::vec3> radiosity, std::span<const glm::vec3> points,
                                std::span<const glm::vec3> normals, std::span<const float> accessibility,
                                const InterreflectionSettings& settings = {});

/// Discs that emit light from their front faces and are not surfels (a ground under the model): centres,
/// unit normals, areas and radiosity (the irradiance units times albedo), one each per disc.
struct DiscEmitters {
    std::vector<glm::vec3> positions, normals;
    std::vector<float> areas;
    std::vector<glm::vec3> radiosity;
};

/// The irradiance `emitters` give each surfel (radiosity may be negative: a change of light), the
/// disc-to-point form factor F = A cos_e cos_i / (pi r^2 + A) summed over every disc in front of the surfel
/// and facing it, times the surfel's accessibility (the share of its hemisphere the surfels leave open:
/// what they hide of the emitters). All pairs: O(surfels x discs). Throws Error on a size mismatch.
std::vector<glm::vec3> irradianceFromDiscs(const Surfels& surfels, std::span<const float> accessibility,
                                           const DiscEmitters& emitters);

/// 1 when a ray from `origin` along the unit direction `dir` meets none of the surfels' discs but `skip`'s
/// (radii grown by sqrt 2, so that the discs close the surface's gaps), else 0.
float discVisibilityFrom(const Surfels& surfels, const SurfelTree& tree, glm::vec3 origin, glm::vec3 dir,
                         std::uint32_t skip = UINT32_MAX);

/// 1 when a ray from surfel i (lifted off it by half its disc radius) along the unit direction `dir`
/// meets none of the other surfels' discs (discVisibilityFrom), else 0; 0 as well when `dir` is below the
/// surfel's tangent plane.
float discVisibility(const Surfels& surfels, const SurfelTree& tree, std::uint32_t i, glm::vec3 dir);

}  // namespace arlight::ao
