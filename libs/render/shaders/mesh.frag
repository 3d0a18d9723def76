#include "latlong.glsl"
#include "shading.glsl"
#include "shadow.glsl"
in vec3 vWorldPos;
in vec3 vNormal;
in vec2 vUv;
in float vAo;
layout(location = 0) out vec4 oColor;
layout(binding = UNIT_PREFILTERED) uniform samplerCube uPrefiltered;
layout(binding = UNIT_DFG) uniform sampler2D uDfg;
layout(binding = UNIT_BASE_COLOR) uniform sampler2D uBaseColorTex;
layout(binding = UNIT_METAL_ROUGH) uniform sampler2D uMetalRoughTex;
layout(binding = UNIT_EMISSIVE) uniform sampler2D uEmissiveTex;
layout(binding = UNIT_OCCLUSION) uniform sampler2D uOcclusionTex;
uniform vec3 uCameraPos;
uniform vec4 uBaseColor;
uniform float uMetallic;
uniform float uRoughness;
uniform float uReflectance;
uniform float uMaxLod;
uniform mat3 uToEnv;  // world direction -> environment map direction
uniform float uIntensity;
uniform bool uHasBaseColorTex;
uniform bool uHasMetalRoughTex;
uniform bool uHasEmissiveTex;
uniform vec3 uEmissive;  // emitted radiance, added after the lighting (not scaled by the probe's intensity)
uniform bool uHasOcclusionTex;
uniform float uOcclusionStrength;

void main() {
    vec3 n = normalize(vNormal);
    vec3 v = normalize(uCameraPos - vWorldPos);
    if (!gl_FrontFacing) n = -n;
    vec4 base = uBaseColor;
    if (uHasBaseColorTex) base *= texture(uBaseColorTex, vUv);
    float metallic = uMetallic, roughness = uRoughness;
    if (uHasMetalRoughTex) {
        vec4 mr = texture(uMetalRoughTex, vUv);
        roughness *= mr.g;
        metallic *= mr.b;
    }
    // The file's baked occlusion and the dynamic AO estimate the same thing: the smaller counts (io/Mesh.h).
    float ao = vAo;
    if (uHasOcclusionTex) ao = min(ao, 1.0 + uOcclusionStrength * (texture(uOcclusionTex, vUv).r - 1.0));
    float visibility[MAX_LIGHTS];
    for (int i = 0; i < MAX_LIGHTS; ++i) visibility[i] = 1.0;
    if (uShadowCount > 0) {
        vec3 geometric = normalize(cross(dFdx(vWorldPos), dFdy(vWorldPos)));
        if (dot(geometric, n) < 0.0) geometric = -geometric;
        for (int i = 0; i < uShadowCount; ++i) visibility[i] = shadowVisibility(i, vWorldPos, geometric);
    }
#ifdef CATCHER
    // The ground as a shadow catcher: the shadow ratio, multiplied onto the plate by blending.
    oColor = vec4(shadowRatio(n, vAo, uToEnv, visibility), 1.0);
#else
    vec3 color = shadeIbl(n, v, base.rgb, metallic, roughness, uReflectance, ao, uPrefiltered, uMaxLod, uDfg, uToEnv, visibility);
    vec3 emitted = uEmissive;
    if (uHasEmissiveTex) emitted *= texture(uEmissiveTex, vUv).rgb;
    oColor = vec4(color * uIntensity + emitted, 1.0);
#endif
}
