// Shared by the AO compute passes: the shadow terms of ShadowTerm.h, the surfel buffers in "slot" order
// (the SurfelTree's order) and the tree's nodes.
// Variants: MODEL 0 = Bunnell's disc, 1 = cosine-weighted disc, 2 = exact triangles near + disc far.
#ifndef MODEL
#define MODEL 1
#endif

const float AO_PI = 3.14159265358979;

layout(std430, binding = 0) readonly buffer PosArea { vec4 posArea[]; };  // position, disc area
layout(std430, binding = 1) readonly buffer Normals { vec4 normals[]; };  // unit normal
layout(std430, binding = 2) readonly buffer Previous { float prevAcc[]; };  // last pass (1 for pass 1)
layout(std430, binding = 3) writeonly buffer Result { float outAcc[]; };
#if MODEL == 2
layout(std430, binding = 4) readonly buffer AdjOffsets { uint adjOffsets[]; };
layout(std430, binding = 5) readonly buffer AdjTriangles { uint adjTriangles[]; };
layout(std430, binding = 6) readonly buffer Triangles { uvec4 triangles[]; };  // corner slots, opacity bits
#endif

struct Node {
    vec4 posArea;       // area-weighted centre, summed area
    vec4 normalRadius;  // area-weighted mean normal, bounding radius
    vec4 unused;        // accessibility on the CPU side; the GPU keeps it in nodeAcc
    uvec4 range;        // first slot, count (0: inner), right child, skip
};
layout(std430, binding = 7) readonly buffer Nodes { Node nodes[]; };

uniform uint uCount;        // number of surfels
uniform float uSide;        // +1: back faces block (Bunnell); -1: front faces block
uniform float uNearDistance;
uniform int uBlend;         // -1: no blend (not the last pass); else PassBlend: 0 last, 1 average, 2 weighted, 3 minmax

// A tree node's addition to its emitter factor (ShadowTerm.h nodeSpread): (1 - |m|) / 4 for its
// area-weighted mean normal m; the disc terms take it as `spread` (0 for a surfel).
float nodeSpread(vec3 m) { return 0.25 * (1.0 - min(1.0, length(m))); }

// Bunnell's disc; d = emitter - receiver, nE already multiplied by uSide.
float discShadow(vec3 d, vec3 nE, float area, vec3 nR, float spread) {
    float d2 = dot(d, d) + 1e-20;
    float inv = inversesqrt(d2);
    float solid = 1.0 - inversesqrt(area / (AO_PI * d2) + 1.0);
    return solid * (clamp(dot(nE, d) * inv, 0.0, 1.0) + spread) * clamp(4.0 * dot(nR, d) * inv, 0.0, 1.0);
}

// Cosine-weighted disc form factor.
float discFormFactor(vec3 d, vec3 nE, float area, vec3 nR, float spread) {
    float d2 = dot(d, d) + 1e-20;
    float inv = inversesqrt(d2);
    return area * (clamp(dot(nE, d) * inv, 0.0, 1.0) + spread) * clamp(dot(nR, d) * inv, 0.0, 1.0) /
           (AO_PI * d2 + area);
}

float discTerm(vec3 d, vec3 nE, float area, vec3 nR, float spread) {
#if MODEL == 0
    return discShadow(d, nE, area, nR, spread);
#else
    return discFormFactor(d, nE, area, nR, spread);
#endif
}

float blendPasses(float previous, float last, int mode) {
    if (mode == 1) return 0.5 * (previous + last);
    if (mode == 2) return 0.4 * previous + 0.6 * last;
    if (mode == 3) return 0.7 * min(previous, last) + 0.3 * max(previous, last);
    return last;
}

void writeResult(uint i, float sum) {
    float a = clamp(1.0 - sum, 0.0, 1.0);
    outAcc[i] = uBlend >= 0 ? blendPasses(prevAcc[i], a, uBlend) : a;
}

#if MODEL == 2
// Lambert's formula for the triangle clipped to the receiver's tangent plane (ShadowTerm.cpp).
float triangleFormFactor(vec3 p, vec3 n, vec3 a, vec3 b, vec3 c) {
    vec3 faceNormal = cross(b - a, c - a);
    if (!(dot(faceNormal, p - a) < 0.0)) return 0.0;
    vec3 q[3] = vec3[3](a - p, b - p, c - p);
    vec3 poly[4];
    int count = 0;
    for (int k = 0; k < 3; ++k) {
        vec3 q0 = q[k], q1 = q[(k + 1) % 3];
        float h0 = dot(n, q0), h1 = dot(n, q1);
        if (h0 >= 0.0) poly[count++] = q0;
        if ((h0 >= 0.0) != (h1 >= 0.0)) poly[count++] = q0 + (h0 / (h0 - h1)) * (q1 - q0);
    }
    if (count < 3) return 0.0;
    float sum = 0.0;
    for (int k = 0; k < count; ++k) {
        vec3 u0 = normalize(poly[k]), u1 = normalize(poly[(k + 1) % count]);
        vec3 cr = cross(u0, u1);
        float len = length(cr);
        if (!(len > 0.0)) continue;
        sum += atan(len, dot(u0, u1)) * dot(n, cr) / len;
    }
    float f = abs(sum) / (2.0 * AO_PI);
    return isnan(f) || isinf(f) ? 0.0 : min(f, 1.0);
}

// How much of emitter j's disc the exact triangles replace (Occlusion.cpp, nearWeight).
float nearWeight(uint i, uint j, vec3 p) {
    if (j == i) return 1.0;
    vec4 e = posArea[j];
    float radius = sqrt(e.w / AO_PI);
    float dist = length(e.xyz - p);
    if (!(dist < 1.5 * uNearDistance * radius)) return 0.0;
    return 1.0 - smoothstep(uNearDistance, 1.5 * uNearDistance, dist / radius);
}

// Near emitter j's part of the correction (Occlusion.cpp, nearCorrection): minus its weighted disc, plus
// the exact form factor of each of its triangles of which it is the near corner of smallest slot.
float nearEmitter(uint i, uint j, float w, vec3 p, vec3 lifted, vec3 n) {
    float sum = 0.0;
    if (j != i) sum -= w * discFormFactor(posArea[j].xyz - p, uSide * normals[j].xyz, posArea[j].w, n, 0.0) * prevAcc[j];
    for (uint k = adjOffsets[j]; k < adjOffsets[j + 1u]; ++k) {
        uvec4 t = triangles[adjTriangles[k]];
        uint c[3] = uint[3](t.x, t.y, t.z);
        float weighted = 0.0;
        bool first = true;
        for (int q = 0; q < 3; ++q) {
            float wc = c[q] == j ? w : nearWeight(i, c[q], p);
            if (wc > 0.0 && c[q] < j) first = false;
            weighted += wc * prevAcc[c[q]];
        }
        if (!first) continue;
        uint b = uSide > 0.0 ? t.y : t.z, cc = uSide > 0.0 ? t.z : t.y;
        sum += triangleFormFactor(lifted, n, posArea[t.x].xyz, posArea[b].xyz, posArea[cc].xyz) * weighted / 3.0 * uintBitsToFloat(t.w);
    }
    return sum;
}

vec3 liftedReceiver(uint i) {
    return posArea[i].xyz + 1e-3 * sqrt(max(posArea[i].w, 1e-12) / AO_PI) * normals[i].xyz;
}

// The whole near-field correction of receiver i: its near emitters found through the tree, skipping a
// node when even a disc of its whole radius would be too far (Occlusion.cpp, findNear).
float nearField(uint i, vec3 p, vec3 n) {
    vec3 lifted = liftedReceiver(i);
    float reach = 1.5 * uNearDistance;
    float sum = 0.0;
    uint stack[64];
    int top = 0;
    stack[top++] = 0u;
    while (top > 0) {
        uint k = stack[--top];
        Node nd = nodes[k];
        float dist = length(nd.posArea.xyz - p);
        if (dist - nd.normalRadius.w >= reach * nd.normalRadius.w) continue;
        if (nd.range.y == 0u) {
            if (top + 2 <= 64) {
                stack[top++] = nd.range.z;
                stack[top++] = k + 1u;
            }
            continue;
        }
        for (uint j = nd.range.x; j < nd.range.x + nd.range.y; ++j) {
            float w = nearWeight(i, j, p);
            if (w > 0.0) sum += nearEmitter(i, j, w, p, lifted, n);
        }
    }
    return sum;
}
#endif
