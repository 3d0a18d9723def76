// The composite and tone curve (Post.cpp applyPost): exposed frame, plus the paper's bloom (BLOOM_PAPER)
// or mixed with the modern one (BLOOM_MODERN), plus glare (GLARE), through the tone curve TONE_OP (a
// constant: llvmpipe would run every curve of a switch on a uniform).
#include "post_common.glsl"
layout(binding = 0) uniform sampler2D uSource;
layout(binding = 1) uniform sampler2D uBloomA;  // paper: half; modern: the accumulated level 0
layout(binding = 2) uniform sampler2D uBloomB;  // paper: quarter
layout(binding = 3) uniform sampler2D uGlare;
uniform float uBloomStrength, uBloomWeight, uBloomLevels, uGlareStrength;
uniform float uWhiteOverride;  // > 0: this white point; else the metered one
layout(location = 0) out vec4 oColor;
vec4 up(sampler2D t, vec2 p) { return bilinear(t, (p + 0.5) * vec2(textureSize(t, 0)) / vec2(textureSize(uSource, 0))); }
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 src = texelFetch(uSource, p, 0);
    vec3 c = src.rgb * eScale;
#if defined(BLOOM_PAPER)
    c += uBloomStrength * (up(uBloomA, vec2(p)).rgb + up(uBloomB, vec2(p)).rgb);
#elif defined(BLOOM_MODERN)
    c = mix(c, up(uBloomA, vec2(p)).rgb / uBloomLevels, uBloomWeight);
#endif
#ifdef GLARE
    c += uGlareStrength * up(uGlare, vec2(p)).rgb;
#endif
    float white = uWhiteOverride > 0.0 ? uWhiteOverride : eWhite;
    oColor = vec4(toneMap(c, TONE_OP, white), clamp(src.a, 0.0, 1.0));
}
