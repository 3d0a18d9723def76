// One AO pass, all pairs: one receiver per invocation, emitters streamed through shared memory in tiles.
#include "ao_common.glsl"

layout(local_size_x = 128) in;

shared vec4 sPosArea[128];
shared vec4 sNormalAcc[128];  // normal (times uSide), emitter's previous accessibility

void main() {
    uint i = gl_GlobalInvocationID.x;
    bool inRange = i < uCount;
    vec3 p = inRange ? posArea[i].xyz : vec3(0.0);
    vec3 n = inRange ? normals[i].xyz : vec3(0.0);
    float sum = 0.0;
    for (uint base = 0u; base < uCount; base += 128u) {
        uint j = base + gl_LocalInvocationID.x;
        // Past the end: area 0, which casts no shadow.
        sPosArea[gl_LocalInvocationID.x] = j < uCount ? posArea[j] : vec4(0.0);
        sNormalAcc[gl_LocalInvocationID.x] = j < uCount ? vec4(uSide * normals[j].xyz, prevAcc[j]) : vec4(0.0);
        memoryBarrierShared();
        barrier();
        for (uint k = 0u; k < 128u; ++k) {
            vec4 e = sPosArea[k];
            vec4 na = sNormalAcc[k];
            sum += discTerm(e.xyz - p, na.xyz, e.w, n, 0.0) * na.w;
        }
        memoryBarrierShared();
        barrier();
    }
    if (!inRange) return;
#if MODEL == 2
    sum += nearField(i, p, n);
#endif
    writeResult(i, sum);
}
