// Display encoding: linear HDR * 2^exposure, clamped, sRGB-encoded (CPU reference: io::encodeSrgb8).
#include "srgb.glsl"
in vec2 vNdc;
layout(location = 0) out vec4 oColor;
layout(binding = 0) uniform sampler2D uHdr;
uniform float uExposureScale;

void main() {
    vec4 hdr = texelFetch(uHdr, ivec2(gl_FragCoord.xy), 0);
    vec3 c = hdr.rgb * uExposureScale;
    oColor = vec4(srgbEncode(c.r), srgbEncode(c.g), srgbEncode(c.b), clamp(hdr.a, 0.0, 1.0));
}
