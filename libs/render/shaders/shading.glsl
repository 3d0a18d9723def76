// The shading model of render/Shading.h (CPU reference: shadeCpu), written once for every pass.
// Diffuse: albedo / pi * E(n) with E from the nine irradiance coefficients and band 4's. Specular: split sum,
// prefiltered(R, roughness) * (f0 A + f90 B), f90 = saturate(50 * 0.33 * f0) (Filament), and the diffuse
// part scaled by (1 - specular albedo) so that energy is not created. Ambient accessibility `ao` scales the
// diffuse part, and the specular part through Lagarde's specular occlusion (Shading.h); `bounce`, the
// irradiance the object bounces onto itself (ao/Interreflection.h), adds to the occluded E. The lights
// extracted from the probe add their cap irradiance and GGX highlights (Shading.h: lightSpecular), times
// their visibility (shadow.glsl; 1 for lights that cast no shadow).
#include "latlong.glsl"
#include "sh_basis.glsl"

// Read as a uniform block, not a storage buffer: the compute pass writes it as one, but a uniform block's
// loads are one for all the pixels of a draw on a software rasteriser, where a storage buffer's are a
// gather per pixel (20 ms of the 63 ms object draw at 1280x720 on llvmpipe). vec4 arrays lay out alike in
// std140 and std430.
layout(std140, binding = UBO_COEFFS) uniform Coeffs { vec4 shRadiance[9]; vec4 shIrradiance[9]; };

// The residual's band-4 irradiance coefficients (sh/Band4.h: what the nine leave out; the CPU projects
// them with each probe).
uniform vec3 uShBand4[9];

vec3 shIrradianceAt(vec3 n) {
    float b[9], b4[9];
    shBasis(n, b);
    shBand4Basis(n, b4);
    vec3 e = vec3(0.0);
    for (int k = 0; k < 9; ++k) e += shIrradiance[k].rgb * b[k] + uShBand4[k] * b4[k];
    return max(e, vec3(0.0));
}

float specularOcclusion(float NoV, float ao, float roughness) {
    float alpha = roughness * roughness;
    return clamp(pow(NoV + ao, exp2(-16.0 * alpha - 1.0)) - 1.0 + ao, 0.0, 1.0);
}

// Lights extracted from the probe (render/Shading.h, sh/Lights.h), environment axes: direction and solid
// angle (w), and power (radiance times solid angle).
uniform int uLightCount;
uniform vec4 uLightDir[MAX_LIGHTS];
uniform vec3 uLightPower[MAX_LIGHTS];

// Projected solid angle of a cap (cos of its half-angle cosS) centred at cosT from the normal.
float capProjectedSolidAngle(float cosT, float cosS) {
    float sin2 = 1.0 - cosS * cosS;
    if (cosT * cosT > sin2) return PI * sin2 * max(cosT, 0.0);
    float sinT = sqrt(max(0.0, 1.0 - cosT * cosT));
    float x = sqrt(max(1.0 / sin2 - 1.0, 0.0));
    float y = clamp(-x * cosT / max(sinT, 1e-12), -1.0, 1.0);
    float s = sinT * sqrt(max(0.0, 1.0 - y * y));
    return max((cosT * acos(y) - x * s) * sin2 + atan(s, x), 0.0);
}

vec3 lightSpecular(vec3 dir, float cosS, vec3 power, vec3 n, vec3 v, vec3 f0, float f90, float roughness) {
    float NoV = clamp(dot(n, v), 1e-4, 1.0);
    vec3 r = reflect(-v, n);
    float sinS = sqrt(max(0.0, 1.0 - cosS * cosS));
    float cosDR = dot(dir, r);
    vec3 l = r;
    if (cosDR < cosS) {
        vec3 t = r - cosDR * dir;
        float tl = length(t);
        l = tl > 1e-6 ? normalize(cosS * dir + sinS * t / tl) : dir;
    }
    float NoL = dot(n, l);
    if (!(NoL > 0.0)) return vec3(0.0);
    vec3 h = normalize(v + l);
    float NoH = clamp(dot(n, h), 0.0, 1.0), VoH = clamp(dot(v, h), 0.0, 1.0);
    float a = max(roughness * roughness, 1e-3), a2 = a * a;
    float dd = NoH * NoH * (a2 - 1.0) + 1.0;
    float D = a2 / (PI * dd * dd);
    float Vis = 0.5 / (NoL * sqrt(NoV * NoV * (1.0 - a2) + a2) + NoV * sqrt(NoL * NoL * (1.0 - a2) + a2));
    vec3 F = f0 + (f90 - f0) * pow(1.0 - VoH, 5.0);
    float ap = min(1.0, a + 0.5 * sinS);
    return D * Vis * F * NoL * (a / ap) * (a / ap) * power;
}

vec3 shadeIbl(vec3 n, vec3 v, vec3 baseColor, float metallic, float roughness, float reflectance, vec3 specularColor, float ao, vec3 bounce,
              samplerCube prefiltered, float maxLod, sampler2D dfgLut, mat3 toEnv, float visibility[MAX_LIGHTS]) {
    float NoV = clamp(dot(n, v), 1e-4, 1.0);
    vec3 f0 = mix(min(vec3(0.16 * reflectance * reflectance) * specularColor, vec3(1.0)), baseColor, metallic);
    float f90 = clamp(dot(f0, vec3(50.0 * 0.33)), 0.0, 1.0);
    vec2 dfg = textureLod(dfgLut, vec2(NoV, roughness), 0.0).rg;
    vec3 specAlbedo = f0 * dfg.x + f90 * dfg.y;
    vec3 diffuseColor = baseColor * (1.0 - metallic);
    vec3 E = shIrradianceAt(toEnv * n);
    vec3 r = reflect(-v, n);
    vec3 spec = textureLod(prefiltered, toEnv * r, roughness * maxLod).rgb;
    vec3 direct = vec3(0.0), directSpec = vec3(0.0);
    vec3 nE = toEnv * n, vE = toEnv * v;
    for (int i = 0; i < uLightCount; ++i) {
        float cosS = clamp(1.0 - uLightDir[i].w / (2.0 * PI), -1.0, 1.0);
        if (!(visibility[i] > 0.0)) continue;
        direct += visibility[i] * uLightPower[i] / uLightDir[i].w * capProjectedSolidAngle(clamp(dot(nE, uLightDir[i].xyz), -1.0, 1.0), cosS);
        if (f90 > 0.0) directSpec += visibility[i] * lightSpecular(uLightDir[i].xyz, cosS, uLightPower[i], nE, vE, f0, f90, roughness);
    }
    return diffuseColor / PI * (E * ao + bounce + direct) * (1.0 - specAlbedo) + spec * specAlbedo * specularOcclusion(NoV, ao, roughness) + directSpec;
}

// Differential rendering (Debevec 1998) on a Lambertian receiver: the share of its diffuse light the
// object leaves it, per channel, (E without the object - what the object takes + what it reflects) / E
// without, where the object takes (1 - ao) of the ambient (SH) part and (1 - visibility) of each light's
// cap, and reflects `bounce` (ao/Interreflection.h: bounceAt). Exactly 1 where nothing is taken or
// reflected, so the plate passes unchanged; above 1 where a bright object lights the ground more than it
// shadows it.
// It comes in two parts: the receiver's light without the object, which depends on its normal alone
// (nE, environment axes: the SH irradiance and each light's cap), and the ratio from that light, the
// accessibility, the bounce and the lights' visibility. A flat ground has one normal, so the catcher
// computes the first part per vertex (mesh.vert) and the second per pixel.
void receiverLight(vec3 nE, out vec3 ambient, out vec3 cap[MAX_LIGHTS]) {
    ambient = shIrradianceAt(nE);
    for (int i = 0; i < MAX_LIGHTS; ++i) cap[i] = vec3(0.0);
    for (int i = 0; i < uLightCount; ++i) {
        float cosS = clamp(1.0 - uLightDir[i].w / (2.0 * PI), -1.0, 1.0);
        cap[i] = uLightPower[i] / uLightDir[i].w * capProjectedSolidAngle(clamp(dot(nE, uLightDir[i].xyz), -1.0, 1.0), cosS);
    }
}

// The shadowed lights a ground ray traces at its vertices (GroundReceiver::tracesLight): 1 for each that the
// vertex's light takes (tracedLightsTaken) instead of the maps; 0 elsewhere.
uniform vec4 uTracedLights;

// What the object takes of the traced lights at a vertex: each light's power times `hidden`, the share of
// it the vertex's rays along the light's shape found blocked, cosine-weighted (GroundReceiver::lightHidden).
vec3 tracedLightsTaken(vec4 hidden) {
    vec3 taken = vec3(0.0);
    for (int i = 0; i < min(uLightCount, MAX_SHADOWS); ++i)
        if (uTracedLights[i] > 0.5) taken += hidden[i] * uLightPower[i];
    return taken;
}

vec3 shadowRatio(vec3 ambient, vec3 cap[MAX_LIGHTS], float ao, vec3 bounce, float visibility[MAX_LIGHTS]) {
    vec3 full = ambient, taken = ambient * (1.0 - ao);
    for (int i = 0; i < uLightCount; ++i) {
        full += cap[i];
        taken += cap[i] * (1.0 - visibility[i]);
    }
    return clamp(1.0 + (bounce - taken) / max(full, vec3(1e-20)), 0.0, 4.0);
}
