// The exposed frame's bright pass, fused with the 2 x 2 box downsamples to level LEVELS (1 or 2; Post.cpp:
// brightPass on scale * HDR at full size, then downsample2 LEVELS times): an output texel of level 1
// averages the bright pass of 2 x 2 texels, one of level 2 that of 4 x 4, each 2 x 2 of them a texel of
// level 1 (clamped at both levels' edges, as the downsamples are). DUAL writes a second bright pass (the
// glare's threshold) from the same reads to output 1.
#include "post_common.glsl"
layout(binding = 0) uniform sampler2D uSource;
uniform float uThreshold, uKnee, uThreshold2, uKnee2;
layout(location = 0) out vec4 oColor;
#ifdef DUAL
layout(location = 1) out vec4 oColor2;
#endif
// Adds the bright passes of the 2 x 2 texels from c to a (and b).
void add4(ivec2 c, ivec2 last, inout vec3 a, inout vec3 b) {
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            vec3 t = fetchClamped(uSource, c + ivec2(i, j), last).rgb * eScale;
            a += brightPass(t, uThreshold, uKnee);
#ifdef DUAL
            b += brightPass(t, uThreshold2, uKnee2);
#endif
        }
}

void main() {
    ivec2 q = ivec2(gl_FragCoord.xy);
    ivec2 last = textureSize(uSource, 0) - 1;
    vec3 a = vec3(0.0), b = vec3(0.0);
#if LEVELS == 1
    add4(2 * q, last, a, b);
    const float norm = 0.25;
#else
    ivec2 lastHalf = last / 2;  // level 1's last texel: ceil(size / 2) - 1
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) add4(2 * min(2 * q + ivec2(i, j), lastHalf), last, a, b);
    const float norm = 1.0 / 16.0;
#endif
    oColor = vec4(norm * a, 1.0);
#ifdef DUAL
    oColor2 = vec4(norm * b, 1.0);
#endif
}
