// Depth of the shadow casters seen from one light (orthographic): the shadow map pass. A cut-out material
// (MASK, and BLEND below half coverage) casts the shadow of what its alpha leaves (shadow.frag).
layout(location = 0) in vec3 aPosition;
layout(location = 2) in vec2 aUv;
layout(location = 4) in vec2 aUv1;
layout(location = 6) in vec4 aColor;
uniform mat4 uModel;
uniform mat4 uLightViewProj;
out vec2 vUv;
out vec2 vUv1;
out float vAlpha;
void main() {
    vUv = aUv;
    vUv1 = aUv1;
    vAlpha = aColor.a;
    gl_Position = uLightViewProj * (uModel * vec4(aPosition, 1.0));
}
