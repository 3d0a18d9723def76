// One bounce (Interreflection.h): per receiver, the tree walk of ao_tree.comp with the emitters' front
// faces toward the receiver, each disc's form factor times its radiosity, scaled to the blocked part of the
// receiver's hemisphere (at most kMaxScale times).
#include "ao_common.glsl"

layout(local_size_x = 64) in;
layout(std430, binding = 12) readonly buffer Radiosity { vec4 radiosity[]; };
layout(std430, binding = 13) readonly buffer NodeRadiosity { vec4 nodeRadiosity[]; };
layout(std430, binding = 14) writeonly buffer Bounce { vec4 bounce[]; };
layout(std430, binding = 16) readonly buffer Accessibility { float accessibility[]; };

uniform float uOpening;
uniform float uBlendBand;
uniform float uMaxScale;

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
    vec3 sum = vec3(0.0);
    float form = 0.0;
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
            float f = w * sw * discFormFactor(d, -nd.normalRadius.xyz, nd.posArea.w, n, 0.0);  // (no spread)
            sum += f * nodeRadiosity[k].rgb;
            form += f;
            childWeight = w * (1.0 - sw);
            if (!(childWeight > 0.0)) continue;
        }
        if (nd.range.y > 0u) {
            for (uint j = nd.range.x; j < nd.range.x + nd.range.y; ++j) {
                if (j == i) continue;
                vec4 e = posArea[j];
                float f = childWeight * discFormFactor(e.xyz - p, -normals[j].xyz, e.w, n, 0.0);
                sum += f * radiosity[j].rgb;
                form += f;
            }
        } else if (top + 2 <= 64) {
            stackNode[top] = nd.range.z;
            stackWeight[top] = childWeight;
            stackNode[top + 1] = k + 1u;
            stackWeight[top + 1] = childWeight;
            top += 2;
        }
    }
    float blocked = 1.0 - clamp(accessibility[i], 0.0, 1.0);
    bounce[i] = vec4(sum * min(blocked / max(form, 1e-12), uMaxScale), 0.0);
}
