// One pass of Kawase's streaks (Post.cpp glareStreaks) for all STREAKS directions at once: streak s takes
// 4 samples uStep pixels apart along uDirs[s] from uSource[s] with the normalised weights uWeights
// (attenuation^(step k) / sum) and per-sample tints. Each streak goes to its own output, or with SUM (the
// last pass) all of them are added into one. One draw per pass instead of one per pass and direction.
// BLOOM_A (with SUM, when the paper bloom's image, its two levels summed, is the streaks' size): the sum times uGlareScale plus
// that image times uBloomScale, so that the composite reads one image where it would read two (on llvmpipe a
// full-frame filtered tap costs about 5 ms at 1280x720).
#include "post_common.glsl"
layout(binding = 0) uniform sampler2D uSource[STREAKS];
uniform vec2 uDirs[STREAKS];
uniform float uStep;
uniform float uWeights[4];
uniform vec3 uTints[4];
#ifdef SUM
layout(location = 0) out vec4 oColor;
#ifdef BLOOM_A
layout(binding = STREAKS) uniform sampler2D uBloomA;
uniform float uGlareScale, uBloomScale;
#endif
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
#if defined(SUM) && defined(BLOOM_A)
    oColor = vec4(uGlareScale * total + uBloomScale * texelFetch(uBloomA, ivec2(f), 0).rgb, 1.0);
#elif defined(SUM)
    oColor = vec4(total, 1.0);
#endif
}
