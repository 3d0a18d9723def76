// One pass of Kawase's streaks (Post.cpp glareStreaks) for all STREAKS directions at once: streak s takes
// 4 samples uStep pixels apart along uDirs[s] from uSource[s] with the normalised weights uWeights
// (attenuation^(step k) / sum) and per-sample tints. Each streak goes to its own output, or with SUM (the
// last pass) all of them are added into one, times uGlareScale. One draw per pass instead of one per pass
// and direction, over the source's box grown by the streaks' reach (post_rect.vert): zero outside it.
#include "post_common.glsl"
layout(binding = 0) uniform sampler2D uSource[STREAKS];
uniform vec2 uDirs[STREAKS];
uniform float uStep;
uniform float uWeights[4];
uniform vec3 uTints[4];
#ifdef SUM
uniform float uGlareScale;
layout(location = 0) out vec4 oColor;
#else
layout(location = 0) out vec4 oColor[STREAKS];
#endif
void main() {
    vec2 f = gl_FragCoord.xy, inv = inverseSize(uSource[0]);  // (the streaks are all the same size)
    vec3 total = vec3(0.0);
    for (int s = 0; s < STREAKS; ++s) {
        vec3 acc = vec3(0.0);
        for (int k = 0; k < 4; ++k) acc += uWeights[k] * uTints[k] * bilinear(uSource[s], f + uDirs[s] * (uStep * float(k)), inv).rgb;
#ifdef SUM
        total += acc;
#else
        oColor[s] = vec4(acc, 1.0);
#endif
    }
#ifdef SUM
    oColor = vec4(uGlareScale * total, 0.0);  // (alpha 0: added onto an image, it leaves its alpha alone)
#endif
}
