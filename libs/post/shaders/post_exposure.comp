// Metering, pass 2 of 2: log-average, percentiles, key, white and eye adaptation (Post.cpp
// computeExposure, Adaptation.cpp), into the ExposureState the other passes read. No readback.
#include "post_common.glsl"
layout(local_size_x = 1) in;
layout(std430, binding = 1) buffer Histogram { uint histogram[256]; };
layout(std430, binding = 2) readonly buffer Partials { float partials[]; };
uniform int uGroups, uCount;
uniform bool uManual;
uniform float uEv, uKey, uWhite;  // uKey / uWhite <= 0: automatic
uniform float uDt;                // seconds since the last frame; < 0: no adaptation (jump)
uniform float uBrighten, uDarken; // half-lives, seconds

float percentile(float q, uint nonzero) {
    float target = q * float(nonzero);
    uint cum = 0u;
    for (int b = 0; b < 256; ++b) {
        cum += histogram[b];
        if (float(cum) >= target && cum > 0u) return exp2(-20.0 + (float(b) + 0.5) * 40.0 / 256.0);
    }
    return 0.0;
}

void main() {
    float sum = 0.0;
    for (int g = 0; g < uGroups; ++g) sum += partials[g];
    uint nonzero = 0u;
    for (int b = 0; b < 256; ++b) nonzero += histogram[b];
    float logAverage = exp2(sum / float(max(uCount, 1)));
    float low = nonzero > 0u ? percentile(0.01, nonzero) : 0.0;
    float high = nonzero > 0u ? percentile(0.99, nonzero) : 0.0;
    bool range = low > 0.0 && high > low;
    float scale;
    if (uManual) {
        scale = exp2(uEv);
    } else {
        float key = uKey > 0.0 ? uKey
                  : (range ? 0.18 * pow(4.0, (2.0 * log2(max(logAverage, 1e-30)) - log2(low) - log2(high)) / (log2(high) - log2(low))) : 0.18);
        scale = key / max(logAverage, 1e-20) * exp2(uEv);
    }
    if (isinf(scale) || isnan(scale) || !(scale > 0.0)) scale = 1.0;
    // Adaptation in EV (first frame, or uDt < 0: jump).
    float target = log2(max(scale, 1e-30));
    float ev = target;
    if (eStarted > 0.0 && uDt >= 0.0 && !isnan(eEv) && !isinf(eEv)) {
        float halfLife = target > eEv ? uBrighten : uDarken;
        ev = target + (eEv - target) * exp2(-uDt / halfLife);
    }
    eEv = ev;
    eScale = exp2(ev);
    eTarget = scale;
    eWhite = uWhite > 0.0 ? uWhite : (range ? max(1.5 * exp2(log2(high) - log2(low) - 5.0), eScale * high) : 1e30);
    eLogAverage = logAverage;
    eLow = low;
    eHigh = high;
    eStarted = 1.0;
}
