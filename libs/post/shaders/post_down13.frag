// Jimenez's 13-tap downsample (Post.cpp downsample13); KARIS weights each box by 1 / (1 + luma). SCALED
// reads the frame and multiplies it by the exposure scale (the first level).
#include "post_common.glsl"
layout(binding = 0) uniform sampler2D uSource;
layout(location = 0) out vec4 oColor;
vec4 tap(ivec2 c, vec2 inv) {
#ifdef SCALED
    return box4(uSource, c, inv) * vec4(vec3(eScale), 1.0);
#else
    return box4(uSource, c, inv);
#endif
}
void main() {
    vec2 inv = inverseSize(uSource);
    ivec2 c = 2 * ivec2(gl_FragCoord.xy) + 1;
    vec4 a = tap(c + ivec2(-2, -2), inv), b = tap(c + ivec2(0, -2), inv), cc = tap(c + ivec2(2, -2), inv);
    vec4 d = tap(c + ivec2(-1, -1), inv), e = tap(c + ivec2(1, -1), inv);
    vec4 f = tap(c + ivec2(-2, 0), inv), g = tap(c, inv), h = tap(c + ivec2(2, 0), inv);
    vec4 i = tap(c + ivec2(-1, 1), inv), j = tap(c + ivec2(1, 1), inv);
    vec4 k = tap(c + ivec2(-2, 2), inv), l = tap(c + ivec2(0, 2), inv), m = tap(c + ivec2(2, 2), inv);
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
