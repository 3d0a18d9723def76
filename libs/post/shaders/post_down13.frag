// Jimenez's 13-tap downsample (Post.cpp downsample13); KARIS weights each box by 1 / (1 + luma). SCALED
// reads the frame and multiplies it by the exposure scale (the first level).
#include "post_common.glsl"
layout(binding = 0) uniform sampler2D uSource;
layout(location = 0) out vec4 oColor;
vec2 inv;
vec4 tap(ivec2 c) {
#ifdef SCALED
    return box4(uSource, c, inv) * vec4(vec3(eScale), 1.0);
#else
    return box4(uSource, c, inv);
#endif
}
void main() {
    inv = inverseSize(uSource);
    ivec2 c = 2 * ivec2(gl_FragCoord.xy) + 1;
    vec4 a = tap(c + ivec2(-2, -2)), b = tap(c + ivec2(0, -2)), cc = tap(c + ivec2(2, -2));
    vec4 d = tap(c + ivec2(-1, -1)), e = tap(c + ivec2(1, -1));
    vec4 f = tap(c + ivec2(-2, 0)), g = tap(c), h = tap(c + ivec2(2, 0));
    vec4 i = tap(c + ivec2(-1, 1)), j = tap(c + ivec2(1, 1));
    vec4 k = tap(c + ivec2(-2, 2)), l = tap(c + ivec2(0, 2)), m = tap(c + ivec2(2, 2));
    vec4 boxes[5] = vec4[5](0.25 * (d + e + i + j), 0.25 * (a + b + f + g), 0.25 * (b + cc + g + h),
                            0.25 * (f + g + k + l), 0.25 * (g + h + l + m));
    const float base[5] = float[5](0.5, 0.125, 0.125, 0.125, 0.125);
    vec4 s = vec4(0.0);
    float wsum = 0.0;
    for (int q = 0; q < 5; ++q) {
#ifdef KARIS
        float wq = base[q] / (1.0 + luminance(boxes[q].rgb));
#else
        float wq = base[q];
#endif
        s += wq * boxes[q];
        wsum += wq;
    }
    oColor = s / wsum;
}
