// Display encoding: linear HDR * 2^exposure, clamped, sRGB-encoded (CPU reference: io::encodeSrgb8), after
// FXAA when asked (uFxaa; CPU reference: render::fxaaCpu): for a one-sample frame on a software rasteriser,
// where MSAA multiplies every draw.
#include "srgb.glsl"
in vec2 vNdc;
layout(location = 0) out vec4 oColor;
layout(binding = 0) uniform sampler2D uHdr;
uniform float uExposureScale;
uniform int uFxaa;

// The frame at pixel position p (pixel centres at + 0.5), bilinear between texel centres, clamped at the
// edges, each texel times the exposure and clamped to [0, 1] first (what the display shows).
vec3 tap(vec2 p) {
    ivec2 size = textureSize(uHdr, 0);
    vec2 q = p - 0.5;
    ivec2 i = ivec2(floor(q));
    vec2 f = q - vec2(i);
    vec3 c[4];
    for (int k = 0; k < 4; ++k) {
        ivec2 t = clamp(i + ivec2(k & 1, k >> 1), ivec2(0), size - 1);
        c[k] = clamp(texelFetch(uHdr, t, 0).rgb * uExposureScale, 0.0, 1.0);
    }
    return mix(mix(c[0], c[1], f.x), mix(c[2], c[3], f.x), f.y);
}

// Perceived lightness, near enough for the edge test: the square root of the luma.
float fxaaLuma(vec3 c) {
    return sqrt(dot(c, vec3(0.299, 0.587, 0.114)));
}

// FXAA (Lottes 2009, the console variant): the edge's direction from the four diagonal neighbours, two or
// four taps along it, the wider blend kept unless it leaves the neighbourhood's range of luma.
vec3 fxaa(vec2 p) {
    const float reduceMin = 1.0 / 128.0, reduceMul = 1.0 / 8.0, spanMax = 8.0;
    // (n: -y, s: +y; the edge's direction is then along it, not across it, for either sign of y)
    float nw = fxaaLuma(tap(p + vec2(-1.0, -1.0))), ne = fxaaLuma(tap(p + vec2(1.0, -1.0)));
    float sw = fxaaLuma(tap(p + vec2(-1.0, 1.0))), se = fxaaLuma(tap(p + vec2(1.0, 1.0)));
    vec3 centre = tap(p);
    float m = fxaaLuma(centre);
    float lo = min(m, min(min(nw, ne), min(sw, se))), hi = max(m, max(max(nw, ne), max(sw, se)));
    vec2 dir = vec2(-((nw + ne) - (sw + se)), (nw + sw) - (ne + se));
    float reduce = max((nw + ne + sw + se) * 0.25 * reduceMul, reduceMin);
    dir = clamp(dir / (min(abs(dir.x), abs(dir.y)) + reduce), vec2(-spanMax), vec2(spanMax));
    vec3 a = 0.5 * (tap(p + dir * (1.0 / 3.0 - 0.5)) + tap(p + dir * (2.0 / 3.0 - 0.5)));
    vec3 b = 0.5 * a + 0.25 * (tap(p - 0.5 * dir) + tap(p + 0.5 * dir));
    float lb = fxaaLuma(b);
    return lb < lo || lb > hi ? a : b;
}

void main() {
    vec4 hdr = texelFetch(uHdr, ivec2(gl_FragCoord.xy), 0);
    vec3 c = uFxaa != 0 ? fxaa(gl_FragCoord.xy) : hdr.rgb * uExposureScale;
    oColor = vec4(srgbEncode(c.r), srgbEncode(c.g), srgbEncode(c.b), clamp(hdr.a, 0.0, 1.0));
}
