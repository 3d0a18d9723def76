// 3 x 3 tent upsample of uLow added to uBase (Post.cpp tentUpsampleAdd).
#include "post_common.glsl"
layout(binding = 0) uniform sampler2D uLow;
layout(binding = 1) uniform sampler2D uBase;
layout(location = 0) out vec4 oColor;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec2 scale = vec2(textureSize(uLow, 0)) / vec2(textureSize(uBase, 0));
    vec2 f = (vec2(p) + 0.5) * scale, inv = inverseSize(uLow);
    vec4 s = vec4(0.0);
    for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) s += float((2 - abs(i)) * (2 - abs(j))) / 16.0 * bilinear(uLow, f + vec2(i, j), inv);
    oColor = texelFetch(uBase, p, 0) + s;
}
