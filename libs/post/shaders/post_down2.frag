// 2 x 2 box downsample, edge-clamped (Post.cpp downsample2).
#include "post_common.glsl"
layout(binding = 0) uniform sampler2D uSource;
layout(location = 0) out vec4 oColor;
void main() { oColor = box4(uSource, 2 * ivec2(gl_FragCoord.xy) + 1, inverseSize(uSource)); }
