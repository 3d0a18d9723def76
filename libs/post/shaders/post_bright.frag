// The exposed frame's bright pass, fused with the first 2 x 2 box downsample (Post.cpp: brightPass on
// scale * HDR at full size, then downsample2): each output texel averages the bright pass of four. DUAL
// writes a second bright pass (the glare's threshold) from the same reads to output 1.
#include "post_common.glsl"
layout(binding = 0) uniform sampler2D uSource;
uniform float uThreshold, uKnee, uThreshold2, uKnee2;
layout(location = 0) out vec4 oColor;
#ifdef DUAL
layout(location = 1) out vec4 oColor2;
#endif
void main() {
    ivec2 c = 2 * ivec2(gl_FragCoord.xy);
    ivec2 last = textureSize(uSource, 0) - 1;
    vec3 t[4] = vec3[4](fetchClamped(uSource, c, last).rgb, fetchClamped(uSource, c + ivec2(1, 0), last).rgb,
                        fetchClamped(uSource, c + ivec2(0, 1), last).rgb,
                        fetchClamped(uSource, c + ivec2(1, 1), last).rgb);
    vec3 a = vec3(0.0), b = vec3(0.0);
    for (int i = 0; i < 4; ++i) {
        a += brightPass(t[i] * eScale, uThreshold, uKnee);
#ifdef DUAL
        b += brightPass(t[i] * eScale, uThreshold2, uKnee2);
#endif
    }
    oColor = vec4(0.25 * a, 1.0);
#ifdef DUAL
    oColor2 = vec4(0.25 * b, 1.0);
#endif
}
