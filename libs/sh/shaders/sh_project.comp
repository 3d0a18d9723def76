// SH projection, pass 1 of 2: each work group sums L(w) Y_lm(w) dw over its share of the samples and
// writes one partial sum (9 RGB). UNIFORM: the paper's N x N sampling; otherwise every texel of the
// lat-long map with its exact solid angle (King, GPU Gems 2 ch. 10).
#include "latlong.glsl"
#include "sh_basis.glsl"
layout(local_size_x = 128) in;
layout(binding = SH_UNIT_ENV) uniform sampler2D uEnv;  // lat-long radiance
layout(std430, binding = SH_SSBO_PARTIALS) writeonly buffer Partials { vec4 partials[]; };  // 9 per group
uniform int uCount;  // samples (N^2) or texels (W * H)
uniform int uN;      // UNIFORM: N; else: the map's width
shared vec3 sSum[128][9];

void main() {
    uint tid = gl_LocalInvocationID.x;
    vec3 acc[9];
    for (int k = 0; k < 9; ++k) acc[k] = vec3(0.0);
    uint stride = gl_NumWorkGroups.x * 128u;
    for (uint i = gl_GlobalInvocationID.x; i < uint(uCount); i += stride) {
        vec3 d;
        vec3 L;
#ifdef UNIFORM
        float x = (float(int(i) / uN) + 0.5) / float(uN), y = (float(int(i) % uN) + 0.5) / float(uN);
        float theta = 2.0 * acos(sqrt(1.0 - x)), phi = 2.0 * PI * y;
        d = vec3(sin(theta) * cos(phi), cos(theta), sin(theta) * sin(phi));
        L = textureLod(uEnv, latlongUv(d), 0.0).rgb;
        L *= 4.0 * PI / float(uCount);
#else
        int W = uN, H = uCount / uN;
        ivec2 t = ivec2(int(i) % W, int(i) / W);
        d = latlongDirection((vec2(t) + 0.5) / vec2(W, H));
        float dw = (2.0 * PI / float(W)) * (cos(PI * float(t.y) / float(H)) - cos(PI * float(t.y + 1) / float(H)));
        L = texelFetch(uEnv, t, 0).rgb * dw;
#endif
        float b[9];
        shBasis(d, b);
        for (int k = 0; k < 9; ++k) acc[k] += L * b[k];
    }
    for (int k = 0; k < 9; ++k) sSum[tid][k] = acc[k];
    memoryBarrierShared();
    barrier();
    for (uint s = 64u; s > 0u; s >>= 1u) {
        if (tid < s)
            for (int k = 0; k < 9; ++k) sSum[tid][k] += sSum[tid + s][k];
        memoryBarrierShared();
        barrier();
    }
    if (tid == 0u)
        for (int k = 0; k < 9; ++k) partials[gl_WorkGroupID.x * 9u + uint(k)] = vec4(sSum[0][k], 0.0);
}
