// Shared by the post passes: the same filters and curves as Post.cpp. Point reads use texelFetch; bilinear
// reads use the hardware filter (one tap instead of four fetches). Image rows are taken as the
// CPU's (row 0 first); uFlipY (where declared) flips the glare's vertical direction for bottom-up frames.
const float POST_PI = 3.14159265358979;

// The exposure of the current frame, written by post_exposure.comp (built with EXPOSURE_WRITE) and read
// by the other passes as a uniform block: a software rasteriser loads a uniform block once per draw, a
// storage buffer once per pixel. The layout is the same in std140 and std430 (scalars only).
#ifdef EXPOSURE_WRITE
layout(std430, binding = 0) buffer ExposureState {
#else
layout(std140, binding = 0) uniform ExposureState {
#endif
    float eScale;   // exposure scale used this frame (adapted)
    float eWhite;   // white point, exposed units
    float eEv;      // adapted log2 scale
    float eTarget;  // this frame's metered scale
    float eLogAverage, eLow, eHigh;
    float eStarted;  // 0 until the first frame
};

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

// The helpers take the texture's size (its last texel, its inverse size) from the caller, which queries
// it once: on llvmpipe a size query and a division per tap cost more than the tap (the composite's three
// taps, measured: the chain at 1280x720 went from 52 to 43 ms).
vec4 fetchClamped(sampler2D t, ivec2 p, ivec2 last) { return texelFetch(t, clamp(p, ivec2(0), last), 0); }

// Bilinear at continuous pixel coordinates f (texel centres at integer + 0.5; inv = 1 / the texture's
// size), by the texture unit's sampler: GpuPost binds linear clamp-to-edge samplers (Post.cpp bilinearClamped), and a zero border for
// the glare source (bilinearZero). Hardware weights may be fixed point (8 fractional bits on most GPUs).
// Measured on llvmpipe: one filtered tap costs less than four texelFetch and the weights, except in the
// blur, whose integer-offset texelFetch taps beat half as many filtered ones (post_blur.frag).
vec4 bilinear(sampler2D t, vec2 f, vec2 inv) { return textureLod(t, f * inv, 0.0); }

vec2 inverseSize(sampler2D t) { return 1.0 / vec2(textureSize(t, 0)); }

// Average of the 2 x 2 texels around the corner (c.x, c.y): one bilinear tap at the corner (weights 1/2).
vec4 box4(sampler2D t, ivec2 c, vec2 inv) { return bilinear(t, vec2(c), inv); }

vec3 brightPass(vec3 c, float threshold, float knee) {
    float br = max(c.r, max(c.g, c.b));
    float rq = clamp(br - threshold + knee, 0.0, 2.0 * knee);
    rq = rq * rq / (4.0 * knee + 1e-5);
    float w = max(rq, br - threshold) / max(br, 1e-5);
    return c * max(w, 0.0);
}

// 0 Reinhard, 1 ACES (Hill), 2 Khronos PBR Neutral, 3 linear.
vec3 toneMap(vec3 c, int op, float white) {
    c = max(c, vec3(0.0));
    if (op == 0) {
        float l = luminance(c);
        if (!(l > 0.0)) return vec3(0.0);
        float ld = l * (1.0 + l / (white * white)) / (1.0 + l);
        return clamp(c * (ld / l), 0.0, 1.0);
    }
    if (op == 1) {
        const mat3 inM = transpose(mat3(0.59719, 0.35458, 0.04823, 0.07600, 0.90834, 0.01566, 0.02840, 0.13383, 0.83777));
        const mat3 outM = transpose(mat3(1.60475, -0.53108, -0.07367, -0.10208, 1.10813, -0.00605, -0.00327, -0.07276, 1.07602));
        vec3 v = inM * c;
        vec3 a = v * (v + 0.0245786) - 0.000090537;
        vec3 b = v * (0.983729 * v + 0.4329510) + 0.238081;
        return clamp(outM * (a / b), 0.0, 1.0);
    }
    if (op == 2) {
        const float startCompression = 0.8 - 0.04, desaturation = 0.15;
        float x = min(c.r, min(c.g, c.b));
        float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
        c -= offset;
        float peak = max(c.r, max(c.g, c.b));
        if (peak < startCompression) return clamp(c, 0.0, 1.0);
        float d = 1.0 - startCompression;
        float newPeak = 1.0 - d * d / (peak + d - startCompression);
        c *= newPeak / peak;
        float g = 1.0 - 1.0 / (desaturation * (peak - newPeak) + 1.0);
        return clamp(mix(c, vec3(newPeak), g), 0.0, 1.0);
    }
    return clamp(c, 0.0, 1.0);
}
