#include "latlong.glsl"
#include "shading.glsl"
#include "shadow.glsl"
#include "material.glsl"
in vec3 vWorldPos;
in vec3 vNormal;
in vec2 vUv;
in vec2 vUv1;
in vec4 vTangent;
in vec4 vColor;
in float vAo;
in vec3 vBounce;
#ifdef CATCHER
flat in vec3 vAmbient;
flat in vec4 vCaps[CAP_VECS];  // mesh.vert: each light's cap, packed
#endif
#ifdef GROUND_VISIBILITY
layout(binding = UNIT_GROUND_VISIBILITY) uniform sampler2D uGroundVisibility;
uniform vec4 uGroundUv;  // world (x, z) -> the baked texture's uv: xz * xy + zw
#endif
#ifdef SCREEN_VISIBILITY_READ
layout(binding = UNIT_SCREEN_VISIBILITY) uniform sampler2D uScreenVisibility;
#endif
layout(location = 0) out vec4 oColor;
#ifdef SCREEN_VISIBILITY_WRITE
layout(location = 1) out vec4 oVisibility;
#endif
layout(binding = UNIT_PREFILTERED) uniform samplerCube uPrefiltered;
layout(binding = UNIT_DFG) uniform sampler2D uDfg;
layout(binding = UNIT_BASE_COLOR) uniform sampler2D uBaseColorTex;
layout(binding = UNIT_METAL_ROUGH) uniform sampler2D uMetalRoughTex;
layout(binding = UNIT_EMISSIVE) uniform sampler2D uEmissiveTex;
layout(binding = UNIT_OCCLUSION) uniform sampler2D uOcclusionTex;
layout(binding = UNIT_NORMAL) uniform sampler2D uNormalTex;
uniform vec3 uCameraPos;
uniform vec4 uBaseColor;
uniform float uMetallic;
uniform float uRoughness;
uniform float uReflectance;
uniform vec3 uSpecularColor;  // a dielectric's F0 tint (KHR_materials_specular's specularColorFactor)
uniform float uMaxLod;
uniform mat3 uToEnv;  // world direction -> environment map direction
uniform float uIntensity;
uniform vec3 uEmissive;  // emitted radiance, added after the lighting (not scaled by the probe's intensity)
uniform float uOcclusionStrength;
uniform float uNormalScale;

// A material texture's texel (1 where the slot is off; UNTEXTURED, a material without textures: always).
vec4 materialTexel(sampler2D s, int slot) {
#ifdef UNTEXTURED
    return vec4(1.0);
#else
    return uTexOn[slot] != 0 ? texture(s, materialUv(slot, vUv, vUv1)) : vec4(1.0);
#endif
}

// Each shadowed light's visibility at this point (1 for the others, and for the lights the ground traces at
// its vertices, whose shadow mesh.vert took into vBounce): the maps' PCSS lookups (shadow.glsl),
// or (GROUND_VISIBILITY, a flat ground in a still scene) as ground_visibility.frag baked them over the
// ground, one filtered tap for all of them (1 outside the baked rectangle: no map reaches there), or
// (SCREEN_VISIBILITY_READ, the object in a still view) as the same pixel's lookups of an earlier frame kept
// them (SCREEN_VISIBILITY_WRITE), one fetch for all of them.
void lightVisibility(vec3 geometric, out float visibility[MAX_LIGHTS]) {
    for (int i = 0; i < MAX_LIGHTS; ++i) visibility[i] = 1.0;
#if defined(GROUND_VISIBILITY)
    vec4 baked = texture(uGroundVisibility, vWorldPos.xz * uGroundUv.xy + uGroundUv.zw);
    for (int i = 0; i < uShadowCount; ++i) visibility[i] = uTracedLights[i] > 0.5 ? 1.0 : baked[i];
#elif defined(SCREEN_VISIBILITY_READ)
    vec4 kept = texelFetch(uScreenVisibility, ivec2(gl_FragCoord.xy), 0);
    for (int i = 0; i < uShadowCount; ++i) visibility[i] = kept[i];
#else
    for (int i = 0; i < uShadowCount; ++i)
        if (!(uTracedLights[i] > 0.5)) visibility[i] = shadowVisibility(i, vWorldPos, geometric);
#endif
#ifdef SCREEN_VISIBILITY_WRITE
    oVisibility = vec4(visibility[0], visibility[1], visibility[2], visibility[3]);
#endif
}

void main() {
    vec3 n = normalize(vNormal);
    vec3 v = normalize(uCameraPos - vWorldPos);
    vec4 tangent = vTangent;
    // A back face (double-sided material) is lit with its frame flipped: normal, tangent and bitangent.
    if (!gl_FrontFacing) n = -n, tangent = -tangent;
    // The shadow lookups' offset direction: the face's own normal, taken before any discard (derivatives).
    vec3 geometric = normalize(cross(dFdx(vWorldPos), dFdy(vWorldPos)));
    if (dot(geometric, n) < 0.0) geometric = -geometric;
    float visibility[MAX_LIGHTS];
#ifdef CATCHER
    // The ground as a shadow catcher: the shadow ratio, multiplied onto the plate by blending. (No material:
    // a software rasteriser would pay for the texture slots' reads even where they are off.)
    lightVisibility(geometric, visibility);
    vec3 cap[MAX_LIGHTS];
    for (int k = 0; k < 3 * MAX_LIGHTS; ++k) cap[k / 3][k % 3] = vCaps[k / 4][k % 4];
    oColor = vec4(shadowRatio(vAmbient, cap, vAo, vBounce, visibility), 1.0);
#else
    vec4 base = uBaseColor * vColor * materialTexel(uBaseColorTex, TEX_BASE_COLOR);
    if (uAlphaMode == ALPHA_MASK && base.a < uAlphaCutoff) discard;
#ifndef UNTEXTURED
    if (uTexOn[TEX_NORMAL] != 0) n = perturbNormal(n, tangent, materialTexel(uNormalTex, TEX_NORMAL).rgb, uNormalScale);
#endif
    vec4 mr = materialTexel(uMetalRoughTex, TEX_METAL_ROUGH);
    float metallic = uMetallic * mr.b, roughness = uRoughness * mr.g;
    // The file's baked occlusion and the dynamic AO estimate the same thing: the smaller counts (io/Mesh.h).
    float ao = vAo;
#ifndef UNTEXTURED
    if (uTexOn[TEX_OCCLUSION] != 0) ao = min(ao, 1.0 + uOcclusionStrength * (materialTexel(uOcclusionTex, TEX_OCCLUSION).r - 1.0));
#endif
    lightVisibility(geometric, visibility);
    vec3 color = shadeIbl(n, v, base.rgb, metallic, roughness, uReflectance, uSpecularColor, ao, vBounce, uPrefiltered, uMaxLod, uDfg, uToEnv, visibility);
    vec3 emitted = uEmissive * materialTexel(uEmissiveTex, TEX_EMISSIVE).rgb;
    // BLEND: the surface covers alpha of what is behind it (blended by the renderer, back to front).
    oColor = vec4(color * uIntensity + emitted, uAlphaMode == ALPHA_BLEND ? base.a : 1.0);
#endif
}
