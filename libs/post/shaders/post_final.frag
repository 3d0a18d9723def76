// The composite and tone curve (Post.cpp applyPost): exposed frame, plus the paper's bloom (BLOOM_PAPER: its
// two levels in one image, post_blur.frag ADD_LOWER, and the glare's streaks where they have its size,
// post_glare.frag) or mixed with the modern one (BLOOM_MODERN), plus the glare's own image (GLARE, scaled
// already), through the tone curve TONE_OP (a constant: llvmpipe would run every curve of a switch on a
// uniform).
#include "post_common.glsl"
layout(binding = 0) uniform sampler2D uSource;
layout(binding = 1) uniform sampler2D uBloomA;  // paper: its two levels summed; modern: the accumulated level 0
layout(binding = 3) uniform sampler2D uGlare;
uniform float uBloomStrength, uBloomWeight, uBloomLevels;
uniform float uWhiteOverride;  // > 0: this white point; else the metered one
layout(location = 0) out vec4 oColor;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 src = texelFetch(uSource, p, 0);
    // Every image added covers the frame, so one normalised coordinate addresses them all: bilinear at
    // each one's own pixel (p + 0.5) * its size / the frame's (Post.cpp upsample), without a size query
    // and a division per image (on llvmpipe, the whole chain at 1280x720 went from 52 to 43 ms).
    vec2 uv = gl_FragCoord.xy / vec2(textureSize(uSource, 0));
    vec3 c = src.rgb * eScale;
#if defined(BLOOM_PAPER)
    c += uBloomStrength * textureLod(uBloomA, uv, 0.0).rgb;
#elif defined(BLOOM_MODERN)
    c = mix(c, textureLod(uBloomA, uv, 0.0).rgb / uBloomLevels, uBloomWeight);
#endif
#ifdef GLARE
    c += textureLod(uGlare, uv, 0.0).rgb;
#endif
    float white = uWhiteOverride > 0.0 ? uWhiteOverride : eWhite;
    oColor = vec4(toneMap(c, TONE_OP, white), clamp(src.a, 0.0, 1.0));
}
