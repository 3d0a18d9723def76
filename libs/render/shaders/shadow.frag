// Depth only (the rasteriser writes gl_FragCoord.z), less what a cut-out's alpha removes: MASK below its
// cutoff, BLEND below one half (a see-through surface casts the shadow of its denser half).
#include "material.glsl"
in vec2 vUv;
in vec2 vUv1;
in float vAlpha;
layout(binding = UNIT_BASE_COLOR) uniform sampler2D uBaseColorTex;
uniform float uBaseAlpha;
void main() {
    if (uAlphaMode == ALPHA_OPAQUE) return;
    float alpha = uBaseAlpha * vAlpha;
    if (uTexOn[TEX_BASE_COLOR] != 0) alpha *= texture(uBaseColorTex, materialUv(TEX_BASE_COLOR, vUv, vUv1)).a;
    if (alpha < (uAlphaMode == ALPHA_MASK ? uAlphaCutoff : 0.5)) discard;
}
