#pragma once
// The image-based shading model, on the CPU: the reference that shaders/shading.glsl must match.
//   L_o = diffuseColor / pi * E(n) * (1 - S) + prefiltered(R, roughness) * S,
//   S = f0 A(NoV, roughness) + f90 B(NoV, roughness), f0 = mix(0.16 reflectance^2, baseColor, metallic),
//   f90 = saturate(50 * 0.33 * (f0.r + f0.g + f0.b)), diffuseColor = baseColor (1 - metallic).
// E(n) is the irradiance of the nine coefficients and band 4's (sh/Band4.h; clamped at 0); A, B the split-sum
// DFG table; reflectance 0 gives a pure Lambertian surface. Ambient occlusion (accessibility `occlusion` in
// [0, 1], from the ao module) multiplies the diffuse term, and the specular term through Lagarde's specular
// occlusion (Moving Frostbite to PBR, 2014),
//   so = saturate((NoV + ao)^(2^(-16 alpha - 1)) - 1 + ao), alpha = roughness^2,
// which is 1 when ao is 1 and 0 when ao is 0, leaves a smooth surface seen head-on less occluded than
// its diffuse part (sqrt(NoV + ao) - 1 + ao at roughness 0: a narrow reflected lobe around the normal
// escapes through the opening that ao measures) and tends to ao as the lobe widens with roughness.
// Interreflection (ao/Interreflection.h) adds the irradiance the object bounces onto itself to the diffuse
// term's, after the occlusion: E(n) occlusion + bounce.
// Lights extracted from the probe (sh/Lights.h) add diffuseColor / pi * capIrradiance * (1 - S) and a GGX
// highlight D V F NoL * power (representative point on the cap nearest R, Karis 2013, with the energy
// normalisation (alpha / alpha')^2, alpha' = alpha + sin(half-angle) / 2); the environment terms then use
// the residual probe, so no light is counted twice.

#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "arlight/core/Image.h"
#include "arlight/envmap/Prefilter.h"
#include "arlight/sh/Band4.h"
#include "arlight/sh/Basis.h"
#include "arlight/sh/Lights.h"

namespace arlight::render {

/// Surface parameters at one point.
struct SurfacePoint {
    glm::vec3 baseColor{0.8f};
    float metallic = 0.0f, roughness = 0.5f, reflectance = 0.5f;
    float occlusion = 1.0f;  ///< ambient accessibility, 1 = unoccluded
    glm::vec3 bounce{
        0.0f};  ///< irradiance the object bounces onto itself here (ao/Interreflection.h), probe units
    glm::vec3 specularColor{1.0f};  ///< a dielectric's F0 tint: F0 = min(0.16 reflectance^2 specularColor, 1)
    glm::vec3 emission{0.0f};       ///< emitted radiance, added to the reflected (io::Material::emissive)
};

/// glTF normal mapping (the CPU reference of material.glsl): the normal-map texel t (linear, in [0, 1]) as
/// (2 t - 1) with X and Y times `scale`, in the frame of `tangent` made orthogonal to unit n, the bitangent
/// sign(w) n x tangent, and n; normalised. A tangent along n leaves n unchanged.
glm::vec3 perturbNormal(const glm::vec3& n, const glm::vec4& tangent, const glm::vec3& texel, float scale);

/// Lagarde's specular occlusion for accessibility ao at NoV and perceptual roughness.
float specularOcclusion(float NoV, float ao, float roughness);

/// GGX highlight (radiance toward v) of one extracted light, Karis' representative point and energy
/// normalisation (the highlight grows with the light's size).
glm::vec3 lightSpecular(const sh::Light& light, const glm::vec3& n, const glm::vec3& v, const glm::vec3& f0,
                        float f90, float roughness);

/// Outgoing radiance toward v (unit, pointing to the viewer) at unit normal n, in probe units: the light
/// reflected, plus s.emission (the renderer scales the reflected part by the environment's intensity, and
/// not the emission).
/// `prefiltered` and `dfg` may be null when the surface has no specular part (reflectance 0, metallic 0).
/// With lights, E and prefiltered are the residual probe's, and each light adds its cap irradiance and
/// highlight times its visibility (the fraction of the cap not in shadow; `visibility` empty or shorter
/// than `lights`: 1 for the rest).
glm::vec3 shadeCpu(const SurfacePoint& s, const glm::vec3& n, const glm::vec3& v,
                   const sh::Irradiance& irradiance, const envmap::PrefilteredCube* prefiltered,
                   const Image<glm::vec2>* dfg, const std::vector<sh::Light>& lights = {},
                   std::span<const float> visibility = {});

/// The display pass's FXAA (display.frag; Lottes 2009, the console variant) on the CPU: `frame` (linear,
/// row 0 at the top) times `exposureScale`, each texel clamped to [0, 1], anti-aliased; linear, alpha kept.
/// Encode it with io::encodeSrgb8 for what the display shows. masked (a frame over a plate, its alpha the
/// renderer's coverage): a pixel whose alpha and whose diagonal neighbours' are all 0 keeps its own value,
/// and alpha is 1.
ImageRGBA fxaaCpu(const ImageRGBA& frame, float exposureScale, bool masked = false);

}  // namespace arlight::render
