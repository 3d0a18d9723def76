// One direction of the object's blur (capture::blurKernel), on both layers at once: uWeights[0..uRadius]
// are the normalised weights of offsets 0..uRadius (symmetric); the edge is replicated, as on the CPU.
layout(binding = 0) uniform sampler2D uObject;
layout(binding = 1) uniform sampler2D uShadow;
uniform int uVertical;  // 0: along x, 1: along y
uniform int uRadius;
uniform float uWeights[KERNEL_SIZE];
layout(location = 0) out vec4 oObject;
layout(location = 1) out vec4 oShadow;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy), last = textureSize(uObject, 0) - 1;
    vec4 o = uWeights[0] * texelFetch(uObject, p, 0), s = uWeights[0] * texelFetch(uShadow, p, 0);
    if (uVertical == 0) {
        for (int k = 1; k <= uRadius; ++k) {
            ivec2 a = ivec2(min(p.x + k, last.x), p.y), b = ivec2(max(p.x - k, 0), p.y);
            o += uWeights[k] * (texelFetch(uObject, a, 0) + texelFetch(uObject, b, 0));
            s += uWeights[k] * (texelFetch(uShadow, a, 0) + texelFetch(uShadow, b, 0));
        }
    } else {
        for (int k = 1; k <= uRadius; ++k) {
            ivec2 a = ivec2(p.x, min(p.y + k, last.y)), b = ivec2(p.x, max(p.y - k, 0));
            o += uWeights[k] * (texelFetch(uObject, a, 0) + texelFetch(uObject, b, 0));
            s += uWeights[k] * (texelFetch(uShadow, a, 0) + texelFetch(uShadow, b, 0));
        }
    }
    oObject = o;
    oShadow = s;
}
