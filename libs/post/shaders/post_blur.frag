// One direction of the separable Gaussian (Post.cpp gaussianBlur): uWeights[0..RADIUS] are the
// normalised weights of offsets 0..RADIUS (symmetric). RADIUS is a constant of the program.
#include "post_common.glsl"
layout(binding = 0) uniform sampler2D uSource;
uniform ivec2 uDirection;
uniform float uWeights[RADIUS + 1];
layout(location = 0) out vec4 oColor;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 last = textureSize(uSource, 0) - 1;
    vec4 s = uWeights[0] * fetchClamped(uSource, p, last);
    for (int k = 1; k <= RADIUS; ++k)
        s += uWeights[k] *
             (fetchClamped(uSource, p + k * uDirection, last) + fetchClamped(uSource, p - k * uDirection, last));
    oColor = s;
}
