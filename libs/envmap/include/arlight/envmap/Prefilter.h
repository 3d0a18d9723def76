#pragma once
// Specular image-based lighting by the split-sum approximation (Karis, "Real Shading in Unreal
// Engine 4", SIGGRAPH 2013 course; Lagarde & de Rousiers, "Moving Frostbite to PBR", 2014):
//   integral L(l) f(l, v) cos = prefiltered(R, roughness) * (F0 * A(NoV, roughness) + B(NoV, roughness)).
// The prefiltered environment is a cube mip chain: level l holds the radiance convolved with the GGX
// lobe of perceptual roughness l / (levels - 1), under the n = v = r assumption, weighted by n.l.
// Level 0 is the environment itself (the paper's SIEM, used for mirrors). The DFG table holds (A, B)
// for GGX with the height-correlated Smith visibility and Schlick's Fresnel.
// Faces follow Projection.h (order +X, -X, +Y, -Y, +Z, -Z, each as seen from inside).

#include <array>
#include <glm/vec2.hpp>
#include <vector>

#include "arlight/envmap/EnvMap.h"

namespace arlight::envmap {

/// Six square face images of one cube level.
using CubeLevel = std::array<ImageRGB, 6>;

/// GGX-prefiltered cube mip chain.
struct PrefilteredCube {
    std::vector<CubeLevel> levels;  ///< level 0 is face side baseSize, each next half the side
    /// Perceptual roughness of level l.
    float roughnessOf(int level) const {
        return levels.size() > 1 ? static_cast<float>(level) / static_cast<float>(levels.size() - 1) : 0.0f;
    }
};

/// Builds the prefiltered chain from any environment. `baseSize` is level 0's face side, `levels` the
/// count (>= 1, at most log2(baseSize) + 1), `samples` the GGX samples per texel (mip-filtered
/// importance sampling, Colbert & Krivanek, GPU Gems 3 ch. 20, so that few samples stay smooth).
PrefilteredCube prefilterGgx(const EnvMap& env, int baseSize = 128, int levels = 6, int samples = 128);

/// Samples a cube level bilinearly (clamped at face edges) along direction d.
glm::vec3 sampleCube(const CubeLevel& level, const glm::vec3& d);

/// Environment resampled into six cube faces of side `size` (box-filtered from the source).
CubeLevel toCubeFaces(const EnvMap& env, int size);

/// GGX D term (Trowbridge-Reitz) for alpha = roughness^2; integrates to 1 over n.h dOmega_h.
double ggxD(double NoH, double alpha);
/// Height-correlated Smith visibility V = G / (4 NoL NoV) for GGX.
double smithGgxCorrelatedV(double NoV, double NoL, double alpha);

/// Split-sum DFG terms (A, B) at one (NoV, perceptual roughness), by importance sampling.
glm::vec2 integrateDfg(float NoV, float roughness, int samples = 512);
/// Table of (A, B): x indexes NoV in (0, 1], y perceptual roughness in [0, 1] (texel centres).
Image<glm::vec2> dfgTable(int size = 64, int samples = 512);

/// The i-th of n points of the Hammersley set in [0, 1)^2.
glm::vec2 hammersley(unsigned i, unsigned n);

}  // namespace arlight::envmap
