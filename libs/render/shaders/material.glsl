// A material's textures, as the mesh and shadow passes read them (render/Renderer.cpp binds them): slot k
// (TEX_BASE_COLOR ...) is on when uTexOn[k] is 1, read with the texture-coordinate set uTexSet[k] through
// uTexTransform[k] (KHR_texture_transform), with its own sampler state.
uniform int uTexOn[TEX_SLOTS];
uniform int uTexSet[TEX_SLOTS];
uniform mat3 uTexTransform[TEX_SLOTS];
uniform int uAlphaMode;  // ALPHA_OPAQUE, ALPHA_MASK, ALPHA_BLEND
uniform float uAlphaCutoff;

vec2 materialUv(int slot, vec2 uv0, vec2 uv1) {
    return (uTexTransform[slot] * vec3(uTexSet[slot] == 1 ? uv1 : uv0, 1.0)).xy;
}

// glTF normal mapping: the texel (2 t - 1, X and Y scaled) in the frame of the tangent made orthogonal to
// n, the bitangent w n x t, and n (render/Shading.h: perturbNormal, the CPU reference).
vec3 perturbNormal(vec3 n, vec4 tangent, vec3 texel, float scale) {
    vec3 t = tangent.xyz - dot(n, tangent.xyz) * n;
    float len = length(t);
    if (!(len > 1e-6)) return n;
    t /= len;
    vec3 b = (tangent.w < 0.0 ? -1.0 : 1.0) * cross(n, t);
    vec3 m = (2.0 * texel - 1.0) * vec3(scale, scale, 1.0);
    vec3 r = t * m.x + b * m.y + n * m.z;
    float lr = length(r);
    return lr > 1e-6 ? r / lr : n;
}
