// One direction of the separable Gaussian (Post.cpp gaussianBlur): uWeights[0..RADIUS] are the
// normalised weights of offsets 0..RADIUS (symmetric). RADIUS is a constant of the program. ADD_LOWER (the
// paper bloom's last pass at its first level): plus the next level's image, bilinear at this pixel (Post.cpp
// bloom: the two levels summed at the first one's size), so that the composite reads one image, not two.
#include "post_common.glsl"
layout(binding = 0) uniform sampler2D uSource;
#ifdef ADD_LOWER
layout(binding = 1) uniform sampler2D uLower;
#endif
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
#ifdef ADD_LOWER
    s += textureLod(uLower, gl_FragCoord.xy / vec2(last + 1), 0.0);
#endif
    oColor = s;
}
