// Percentage-closer soft shadows (Fernando 2005) for the lights extracted from the probe, which are caps of
// half-angle s: a distant source of angular radius s seen past a blocker at distance t in front of the
// receiver is partly hidden over a disc of radius t tan s around the receiver's projection in the map, so
// the visible fraction of the cap is the fraction of that disc not covered by blockers (exact for a
// blocker plane parallel to the map). Steps per light:
//   1. Blocker search over a disc of radius (d_receiver - d_near) tan s: the mean depth of the taps in
//      front of the receiver. None: fully lit; all: in the umbra (the filter disc below is never wider).
//   2. Filter: the fraction of taps, each a bilinear depth comparison, that the receiver passes, over a
//      disc of radius (d_receiver - d_blocker) tan s (at least one texel).
// Each tap compares against the receiver's plane at that tap (receiver-plane depth, Isidoro 2006), so wide
// kernels on surfaces oblique to the light do not shadow themselves. Taps lie on a Vogel disc turned per
// pixel by interleaved gradient noise (Jimenez 2014). Depths are in world units from the map's near plane.
uniform int uShadowCount;
uniform mat4 uShadowMatrix[MAX_SHADOWS];  // world -> (map u, map v, depth 0..1)
uniform mat3 uShadowRotation[MAX_SHADOWS];  // world -> light view axes (z toward the light)
uniform vec4 uShadowParams[MAX_SHADOWS];  // x: map extent (world units per uv), y: depth range (world), z: tan s, w: texel (world)
uniform int uBlockerSamples;
uniform int uFilterSamples;
// The Vogel discs of uBlockerSamples and uFilterSamples taps (unit radius), k -> sqrt((k + 0.5) / n) at
// angle k times the golden angle; turned per pixel.
uniform vec2 uBlockerDisc[64];
uniform vec2 uFilterDisc[64];
layout(binding = UNIT_SHADOW_DEPTH) uniform sampler2DArray uShadowDepth; // nearest, no comparison
layout(binding = UNIT_SHADOW_COMPARE) uniform sampler2DArrayShadow uShadowCompare;  // bilinear comparison

float interleavedGradientNoise(vec2 pixel) {
    return fract(52.9829189 * fract(dot(pixel, vec2(0.06711056, 0.00583715))));
}

// Visible fraction of shadowed light i at world position p with unit geometric normal n.
float shadowVisibility(int i, vec3 p, vec3 n) {
    vec4 params = uShadowParams[i];
    float extent = params.x, range = params.y, tanS = params.z, texel = params.w;
    vec3 nl = uShadowRotation[i] * n;
    // Normal offset: one texel along the normal where the surface turns from the light.
    float NoL = nl.z;
    p += n * texel * (1.5 - NoL);
    vec3 c = (uShadowMatrix[i] * vec4(p, 1.0)).xyz;
    if (any(lessThan(c.xy, vec2(0.0))) || any(greaterThan(c.xy, vec2(1.0))) || c.z <= 0.0) return 1.0;
    float dr = min(c.z, 1.0) * range;
    // Depth change per world unit across the map along the receiver's plane (view z toward the light).
    vec2 gradient = abs(nl.z) > 0.05 ? nl.xy / nl.z : vec2(0.0);
    gradient = clamp(gradient, vec2(-20.0), vec2(20.0));
    float bias = 1.5 * texel;
    float turn = 6.28318531 * interleavedGradientNoise(gl_FragCoord.xy);
    mat2 rotate = mat2(cos(turn), sin(turn), -sin(turn), cos(turn));

    // 1. Blockers.
    float searchRadius = max(dr * tanS, texel);
    float blockerSum = 0.0;
    int blockers = 0;
    for (int k = 0; k < uBlockerSamples; ++k) {
        vec2 o = rotate * uBlockerDisc[k] * searchRadius;
        float d = texture(uShadowDepth, vec3(c.xy + o / extent, float(i))).r * range;
        if (d < dr + dot(gradient, o) - bias) {
            blockerSum += d;
            ++blockers;
        }
    }
    if (blockers == 0) return 1.0;
    // Every tap blocked: the filter disc, never wider than the search disc, is in the umbra.
    if (blockers == uBlockerSamples) return 0.0;
    float db = blockerSum / float(blockers);

    // 2. Filter over the penumbra.
    float radius = max((dr - db) * tanS, texel);
    float lit = 0.0;
    for (int k = 0; k < uFilterSamples; ++k) {
        vec2 o = rotate * uFilterDisc[k] * radius;
        float ref = (dr + dot(gradient, o) - bias) / range;
        lit += texture(uShadowCompare, vec4(c.xy + o / extent, float(i), ref));
    }
    return lit / float(uFilterSamples);
}
