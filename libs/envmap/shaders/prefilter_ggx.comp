// Per-frame specular prefilter, step 2 (CPU reference: envmap::prefilterGgx): one level of the GGX
// prefiltered cube, n = v = r, each texel the NoL-weighted mean of `uSamples` Hammersley importance samples
// of the GGX lobe read from the source cube's mip chain at the level whose texels match the sample's solid
// angle (Colbert & Krivanek, GPU Gems 3 ch. 20).
#include "latlong.glsl"
#include "cube.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform samplerCube uSource;  // level 0 and its 2 x 2 mip chain
layout(rgba16f, binding = 0) writeonly uniform imageCube uOut;
uniform int uSize;      // face side of this level
uniform int uSamples;
uniform float uAlpha;   // roughness^2 (at least 1e-4)
uniform float uBaseTexelSolidAngle;  // 4 pi / (6 base^2)
uniform float uMaxLod;  // the source's last level

vec2 hammersley(uint i, uint n) {
    return vec2(float(i) / float(n), float(bitfieldReverse(i)) * 2.3283064365386963e-10);
}

void main() {
    ivec3 p = ivec3(gl_GlobalInvocationID);
    if (p.x >= uSize || p.y >= uSize) return;
    vec3 n = normalize(glCubeDirection(p.z, (vec2(p.xy) + 0.5) / float(uSize)));
    vec3 up = abs(n.y) < 0.999 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 t = normalize(cross(up, n)), b = cross(n, t);
    float a2 = uAlpha * uAlpha;
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (int i = 0; i < uSamples; ++i) {
        vec2 xi = hammersley(uint(i), uint(uSamples));
        float phi = 2.0 * PI * xi.x;
        float cosT = sqrt((1.0 - xi.y) / (1.0 + (a2 - 1.0) * xi.y)), sinT = sqrt(max(0.0, 1.0 - cosT * cosT));
        vec3 h = sinT * cos(phi) * t + sinT * sin(phi) * b + cosT * n;
        vec3 l = 2.0 * cosT * h - n;
        float NoL = dot(n, l);
        if (NoL <= 0.0) continue;
        float d = cosT * cosT * (a2 - 1.0) + 1.0;
        float pdf = a2 / (PI * d * d) / 4.0;
        float lod = clamp(0.5 * log2(1.0 / (float(uSamples) * pdf + 1e-12) / uBaseTexelSolidAngle) + 1.0, 0.0, uMaxLod);
        sum += textureLod(uSource, l, lod).rgb * NoL;
        weight += NoL;
    }
    imageStore(uOut, p, vec4(weight > 0.0 ? sum / weight : vec3(0.0), 1.0));
}
