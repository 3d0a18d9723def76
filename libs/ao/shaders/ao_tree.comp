// One AO pass over the disc tree (SurfelTree.h): per receiver, a depth-first traversal that uses far
// nodes whole, opens near ones, and mixes the two in the blend band (the weight travels on the stack).
#include "ao_common.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = 8) readonly buffer NodeAcc { float nodeAcc[]; };

uniform float uOpening;
uniform float uBlendBand;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= uCount) return;
    vec3 p = posArea[i].xyz, n = normals[i].xyz;
    uint stackNode[64];
    float stackWeight[64];
    int top = 0;
    stackNode[top] = 0u;
    stackWeight[top] = 1.0;
    ++top;
    float sum = 0.0;
    while (top > 0) {
        --top;
        uint k = stackNode[top];
        float w = stackWeight[top];
        Node nd = nodes[k];
        vec3 d = nd.posArea.xyz - p;
        float dist = length(d);
        float open = uOpening * nd.normalRadius.w;
        float childWeight = w;
        if (dist > open) {
            float sw = smoothstep(open, open * (1.0 + uBlendBand), dist);
            sum += w * sw * discTerm(d, uSide * nd.normalRadius.xyz, nd.posArea.w, n, nodeSpread(nd.normalRadius.xyz)) *
                   nodeAcc[k];
            childWeight = w * (1.0 - sw);
            if (!(childWeight > 0.0)) continue;
        }
        if (nd.range.y > 0u) {
            float leaf = 0.0;
            for (uint j = nd.range.x; j < nd.range.x + nd.range.y; ++j) {
                vec4 e = posArea[j];
                if (j != i) leaf += discTerm(e.xyz - p, uSide * normals[j].xyz, e.w, n, 0.0) * prevAcc[j];
            }
            sum += childWeight * leaf;
        } else if (top + 2 <= 64) {
            stackNode[top] = nd.range.z;
            stackWeight[top] = childWeight;
            stackNode[top + 1] = k + 1u;
            stackWeight[top + 1] = childWeight;
            top += 2;
        }
    }
#if MODEL == 2
    sum += nearField(i, p, n);
#endif
    writeResult(i, sum);
}
