// The plate as 8-bit sRGB codes (io::encodeSrgb8): the output's pixels wherever the layers leave it.
#include "srgb.glsl"
layout(binding = 0) uniform sampler2D uPlate;  // linear
layout(location = 0) out vec4 oColor;
void main() {
    vec4 p = texelFetch(uPlate, ivec2(gl_FragCoord.xy), 0);
    oColor = vec4(srgbEncode(p.rgb), clamp(p.a, 0.0, 1.0));
}
