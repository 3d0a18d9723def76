// Per-frame specular prefilter, step 1 (CPU reference: envmap::toCubeFaces): the lat-long environment
// resampled into the six GL cube faces of the source cube's level 0, each texel the mean of k x k
// bilinear samples over its footprint. The source's mip chain (2 x 2 means) is then built by GL.
#include "latlong.glsl"
#include "cube.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uEnv;  // lat-long radiance
layout(rgba16f, binding = 0) writeonly uniform imageCube uOut;
uniform int uSize;  // face side
uniform int uK;     // samples per axis

void main() {
    ivec3 p = ivec3(gl_GlobalInvocationID);
    if (p.x >= uSize || p.y >= uSize) return;
    vec3 sum = vec3(0.0);
    for (int j = 0; j < uK; ++j)
        for (int i = 0; i < uK; ++i) {
            vec2 st = (vec2(p.xy) + (vec2(i, j) + 0.5) / float(uK)) / float(uSize);
            sum += textureLod(uEnv, latlongUv(normalize(glCubeDirection(p.z, st))), 0.0).rgb;
        }
    imageStore(uOut, p, vec4(sum / float(uK * uK), 1.0));
}
