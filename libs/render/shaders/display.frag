// Display encoding: linear HDR * 2^exposure, clamped, sRGB-encoded (CPU reference: io::encodeSrgb8), after
// FXAA when built with FXAA (CPU reference: render::fxaaCpu; the frame is bound with a linear sampler):
// for a one-sample frame on a software rasteriser, where MSAA multiplies every draw. Two programs, not a
// uniform switch: a software rasteriser runs both sides of a branch, masked, so a switched-off FXAA would
// cost as much as FXAA (86 ms against 9 ms at 1280x720 on llvmpipe). MASKED (a frame over a plate, whose
// alpha is the coverage of what the renderer drew): FXAA only at pixels where the renderer drew, at the pixel
// or a diagonal neighbour; elsewhere the photograph as it is. uAlphaFloor: 1 over a plate (the picture is
// opaque), else 0.
#include "srgb.glsl"
in vec2 vNdc;
layout(location = 0) out vec4 oColor;
layout(binding = 0) uniform sampler2D uHdr;
uniform float uExposureScale;
uniform float uAlphaFloor;

#ifdef FXAA
// The texel t (clamped to the frame) times the exposure, clamped to [0, 1] (what the display shows), and its
// alpha.
vec4 texel(ivec2 t, ivec2 size) {
    vec4 v = texelFetch(uHdr, clamp(t, ivec2(0), size - 1), 0);
    return vec4(clamp(v.rgb * uExposureScale, 0.0, 1.0), v.a);
}

// The frame at pixel position p (pixel centres at + 0.5), bilinear between texel centres (the sampler's
// linear filter), clamped at the edges, then exposed and clamped to [0, 1]. inv: 1 / the frame's size (at
// level 0 explicitly, and no division per tap).
vec3 tap(vec2 p, vec2 inv) {
    return clamp(textureLod(uHdr, p * inv, 0.0).rgb * uExposureScale, 0.0, 1.0);
}

// Perceived lightness, near enough for the edge test: the square root of the luma.
float fxaaLuma(vec3 c) {
    return sqrt(dot(c, vec3(0.299, 0.587, 0.114)));
}

// FXAA (Lottes 2009, the console variant): the edge's direction from the four diagonal neighbours, two or
// four taps along it, the wider blend kept unless it leaves the neighbourhood's range of luma.
// (The centre and its diagonal neighbours are whole texels: one fetch each.) `cover`: the largest alpha of
// the diagonal neighbours.
vec3 fxaa(ivec2 t, ivec2 size, vec3 hdr, out float cover) {
    const float reduceMin = 1.0 / 128.0, reduceMul = 1.0 / 8.0, spanMax = 8.0;
    vec2 p = vec2(t) + 0.5;
    // (n: -y, s: +y; the edge's direction is then along it, not across it, for either sign of y)
    vec4 tnw = texel(t + ivec2(-1, -1), size), tne = texel(t + ivec2(1, -1), size);
    vec4 tsw = texel(t + ivec2(-1, 1), size), tse = texel(t + ivec2(1, 1), size);
    cover = max(max(tnw.a, tne.a), max(tsw.a, tse.a));
    float nw = fxaaLuma(tnw.rgb), ne = fxaaLuma(tne.rgb), sw = fxaaLuma(tsw.rgb), se = fxaaLuma(tse.rgb);
    vec3 centre = clamp(hdr * uExposureScale, 0.0, 1.0);
    float m = fxaaLuma(centre);
    float lo = min(m, min(min(nw, ne), min(sw, se))), hi = max(m, max(max(nw, ne), max(sw, se)));
    vec2 dir = vec2(-((nw + ne) - (sw + se)), (nw + sw) - (ne + se));
    float reduce = max((nw + ne + sw + se) * 0.25 * reduceMul, reduceMin);
    dir = clamp(dir / (min(abs(dir.x), abs(dir.y)) + reduce), vec2(-spanMax), vec2(spanMax));
    vec2 s = 1.0 / vec2(size);
    vec3 a = 0.5 * (tap(p + dir * (1.0 / 3.0 - 0.5), s) + tap(p + dir * (2.0 / 3.0 - 0.5), s));
    vec3 b = 0.5 * a + 0.25 * (tap(p - 0.5 * dir, s) + tap(p + 0.5 * dir, s));
    float lb = fxaaLuma(b);
    return lb < lo || lb > hi ? a : b;
}

#endif

void main() {
    ivec2 t = ivec2(gl_FragCoord.xy);
    vec4 hdr = texelFetch(uHdr, t, 0);
#ifdef FXAA
    float cover;
    vec3 c = fxaa(t, textureSize(uHdr, 0), hdr.rgb, cover);
#ifdef MASKED
    if (!(max(cover, hdr.a) > 0.0)) c = hdr.rgb * uExposureScale;
#endif
#else
    vec3 c = hdr.rgb * uExposureScale;
#endif
    oColor = vec4(srgbEncode(c.r), srgbEncode(c.g), srgbEncode(c.b), max(clamp(hdr.a, 0.0, 1.0), uAlphaFloor));
}
