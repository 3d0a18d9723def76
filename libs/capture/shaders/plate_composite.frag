// The AR picture over the plate, 8-bit sRGB, as capture::compositeOverPlate (PlateLook.cpp, its CPU
// reference) makes it and io::encodeSrgb8 encodes it: the object's colour mapped to the camera's, the
// shadow ratio desaturated alike, out = object + (1 - a) ratio plate, the plate's noise on the encoded
// values where the object covers; the plate's own pixel wherever the layers leave it as it is. The target
// holds the picture row 0 first (gl_FragCoord.y is the picture's row), so it is read back as it is.
#include "srgb.glsl"
#include "plate_look.glsl"
layout(binding = 0) uniform sampler2D uObject;  // the render's size, row 0 at the bottom
layout(binding = 1) uniform sampler2D uShadow;
layout(binding = 2) uniform sampler2D uPlate;  // linear, row 0 at the top
layout(binding = 4) uniform sampler2D uCodes;  // the plate as 8-bit codes (plate_encode.frag)
#ifdef LENS
layout(binding = 3) uniform sampler2D uLens;  // per plate pixel, where it reads the render (row 0 at the top)
#endif
uniform vec4 uValid;  // the render pixels the layers hold (x0, y0, x1, y1, from the top): elsewhere untouched
uniform bool uNoiseOn;
uniform vec3 uNoise[NOISE_BINS];
uniform uint uSeed;
layout(location = 0) out vec4 oColor;

// A render pixel, (x, y) counted from the top.
vec4 layer(sampler2D t, ivec2 p) {
    return texelFetch(t, ivec2(p.x, textureSize(t, 0).y - 1 - p.y), 0);
}

// capture::sampleBilinear: a + t (b - a), exact where the neighbours are equal.
vec4 bilinear(sampler2D t, vec2 s) {
    ivec2 size = textureSize(t, 0);
    ivec2 p0 = clamp(ivec2(s), ivec2(0), max(ivec2(0), size - 2));
    ivec2 p1 = min(p0 + 1, size - 1);
    vec2 f = clamp(s - vec2(p0), 0.0, 1.0);
    vec4 top = layer(t, p0) + f.x * (layer(t, ivec2(p1.x, p0.y)) - layer(t, p0));
    vec4 bottom = layer(t, ivec2(p0.x, p1.y)) + f.x * (layer(t, p1) - layer(t, ivec2(p0.x, p1.y)));
    return top + f.y * (bottom - top);
}

// NoiseModel::at: linear between the bins' centres.
vec3 noiseAt(float level) {
    float t = clamp(level * float(NOISE_BINS) - 0.5, 0.0, float(NOISE_BINS - 1));
    int b = min(int(t), NOISE_BINS - 2);
    return uNoise[b] + (t - float(b)) * (uNoise[b + 1] - uNoise[b]);
}

uint hash(uint v) {
    v ^= v >> 16u;
    v *= 0x7feb352du;
    v ^= v >> 15u;
    v *= 0x846ca68bu;
    v ^= v >> 16u;
    return v;
}

// PlateLook.cpp's gaussian(): the same hash, Box-Muller.
float gaussian(uint x, uint y, uint c) {
    uint h1 = hash((x * 0x9E3779B1u) ^ hash((y * 0x85EBCA77u) ^ hash(c + 3u * uSeed + 0x27D4EB2Fu)));
    uint h2 = hash(h1 ^ 0x165667B1u);
    float u1 = (float(h1 >> 8u) + 0.5) / 16777216.0;
    float u2 = float(h2 >> 8u) / 16777216.0;
    return sqrt(-2.0 * log(u1)) * cos(6.2831853 * u2);
}

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 kept = texelFetch(uCodes, px, 0);
#ifdef LENS
    vec2 s = texelFetch(uLens, px, 0).xy;  // (-1, -1) where the lens has no inverse
    if (!(s.x >= uValid.x && s.y >= uValid.y && s.x <= uValid.z && s.y <= uValid.w)) {
        oColor = kept;
        return;
    }
    vec4 o = bilinear(uObject, s), r = bilinear(uShadow, s);
#else
    if (!(px.x >= int(uValid.x) && px.y >= int(uValid.y) && px.x <= int(uValid.z) && px.y <= int(uValid.w))) {
        oColor = kept;
        return;
    }
    vec4 o = layer(uObject, px), r = layer(uShadow, px);
#endif
    o = lookObject(o);
    r.rgb = lookRatio(r.rgb);
    if (untouched(o, r.rgb)) {
        oColor = kept;
        return;
    }
    vec4 plate = texelFetch(uPlate, px, 0);
    float a = clamp(o.a, 0.0, 1.0);
    vec3 c = o.rgb + (1.0 - a) * r.rgb * plate.rgb;
    vec3 e = srgbEncode(c);
    if (a > kNone && uNoiseOn) {
        vec3 sigma = noiseAt(luminance(e)) * a;
        for (int k = 0; k < 3; ++k)
            if (c[k] <= 1.0) e[k] = clamp(e[k] + sigma[k] * gaussian(uint(px.x), uint(px.y), uint(k)), 0.0, 1.0);
    }
    oColor = vec4(e, kept.a);
}
