#pragma once
// Shadow terms: how much of a receiver's cosine-weighted hemisphere one emitter blocks.
//
//  - discShadow: Bunnell's disc approximation (GPU Gems 2, ch. 14; PAPER.md section 2),
//      shadow = (1 - 1 / sqrt(A / (pi r^2) + 1)) * saturate(cos_E) * saturate(4 cos_R),
//    where the bracket is the solid-angle fraction of a disc of area A seen on its axis at distance r,
//    cos_R = n_R . v and cos_E = n_E . v, v the unit vector from receiver to emitter. As in Bunnell's
//    chapter, light is blocked by an element's back face: the receiver sees the emitter from behind
//    (cos_E > 0). For a closed occluder every blocked ray passes through one back face, so each occluder
//    counts once, and a point inside a closed surface (which sees only back faces) is fully occluded;
//    measured against ray tracing on the shipped models this is 3 to 6 times more accurate than the
//    front-face test (docs/ambient-occlusion.md). Open single-sided surfaces (a lone wall, a ground plane)
//    need the front-face test: pass -n_E (Settings::emitterSide). The same expressions are in
//    shaders/ao_common.glsl.
//    The bracket is an unweighted solid-angle fraction and the receiver factor saturate(4 cos_R) a
//    soft cut, so the term is not the cosine-weighted quantity that ambient occlusion is.
//  - discFormFactor: the cosine-weighted disc, A cos_E cos_R / (pi r^2 + A): the exact form factor of a
//    disc seen on its axis (A / (pi r^2 + A) = sin^2 of its half-angle), the point-to-area form factor
//    A cos_E cos_R / (pi r^2) far away. The same quantity as ray-traced ambient occlusion measures.
//  - triangleFormFactor: the exact point-to-polygon form factor (Lambert's formula) of a triangle
//    clipped to the receiver's tangent plane: the fraction of the cosine-weighted hemisphere it covers,
//    which is what ray-traced ambient occlusion measures, for a receiver behind the triangle (seeing its
//    back face, as above). Used near the receiver, where the disc is worst (contact, creases).

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace arlight::ao {

/// What an aggregate disc (a tree node: surfels of summed area A whose area-weighted mean normal is m,
/// |m| <= 1) adds to its emitter factor sat(m . v). The node stands for the sum of A_j sat(n_j . v) over its
/// surfels, which is never less than A sat(m . v) (sat is convex) and is more the more their normals
/// spread: with the mean normal alone the tree's occlusion came out light (the bunny's blocked part 13%
/// under the pairs', Suzanne's 12%; docs/ambient-occlusion.md). Taking a share |m| of the node's normals
/// along m and the rest spread evenly over the sphere, the sum is A (sat(m . v) + (1 - |m|) / 4): exact
/// for a flat node and for normals spread evenly, and right on average over directions for any node (the
/// mean of sat(n . v) over the directions v is 1/4 for every unit n). Returns (1 - |m|) / 4.
inline float nodeSpread(glm::vec3 meanNormal) {
    return 0.25f * (1.0f - std::min(1.0f, glm::length(meanNormal)));
}

/// Bunnell's disc shadow of an emitter (area, unit normal nE, at offset d = emitter - receiver) on a
/// receiver with unit normal nR; 0 unless the receiver is behind the emitter.
inline float discShadow(glm::vec3 d, glm::vec3 nE, float area, glm::vec3 nR) {
    const float d2 = glm::dot(d, d) + 1e-20f;
    const float inv = 1.0f / std::sqrt(d2);
    const float cosE = glm::dot(nE, d) * inv;
    const float cosR = glm::dot(nR, d) * inv;
    const float solid = 1.0f - 1.0f / std::sqrt(area / (3.14159265358979f * d2) + 1.0f);
    return solid * std::clamp(cosE, 0.0f, 1.0f) * std::clamp(4.0f * cosR, 0.0f, 1.0f);
}

/// The cosine-weighted disc form factor of the same emitter on the same receiver.
inline float discFormFactor(glm::vec3 d, glm::vec3 nE, float area, glm::vec3 nR) {
    const float d2 = glm::dot(d, d) + 1e-20f;
    const float inv = 1.0f / std::sqrt(d2);
    const float cosE = std::clamp(glm::dot(nE, d) * inv, 0.0f, 1.0f);
    const float cosR = std::clamp(glm::dot(nR, d) * inv, 0.0f, 1.0f);
    return area * cosE * cosR / (3.14159265358979f * d2 + area);
}

/// The exact form factor from a receiver point p with unit normal n to the triangle (a, b, c) clipped
/// to the half-space in front of n; 0 unless the receiver sees the triangle's back (counter-clockwise
/// front faces). In [0, 1].
float triangleFormFactor(glm::vec3 p, glm::vec3 n, glm::vec3 a, glm::vec3 b, glm::vec3 c);

}  // namespace arlight::ao
