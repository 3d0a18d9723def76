// Each shadowed light's visibility on a flat ground (shadow.glsl's PCSS), baked over a rectangle of it, one
// texel per ground point: it depends on the ground point alone, not on the camera, so the ground of a still
// scene, a catcher or drawn, reads it with one filtered tap from any view (ShadowMaps::bakeGround). The
// ground's geometric normal is +Y. Channel i is light i (1 for the lights that cast no shadow).
#include "shadow.glsl"
in vec2 vNdc;
uniform vec4 uGroundUv;  // world (x, z) -> uv: xz * xy + zw
uniform float uGroundHeight;
layout(location = 0) out vec4 oVisibility;
void main() {
    vec2 xz = (vNdc * 0.5 + 0.5 - uGroundUv.zw) / uGroundUv.xy;
    vec3 p = vec3(xz.x, uGroundHeight, xz.y);
    vec4 v = vec4(1.0);
    for (int i = 0; i < uShadowCount; ++i) v[i] = shadowVisibility(i, p, vec3(0.0, 1.0, 0.0));
    oVisibility = v;
}
