// SH projection, pass 2 of 2: sums the partials, adds an offset (the lights' cap mismatch), applies the clamped-cosine factors A_l and an optional
// Lanczos window, and writes radiance and irradiance coefficients for the shading passes (no readback),
// optionally blended with the previous frame's (exponential smoothing with a time constant).
layout(local_size_x = 9) in;
layout(std430, binding = SH_SSBO_PARTIALS) readonly buffer Partials { vec4 partials[]; };
layout(std430, binding = SH_SSBO_COEFFS) buffer Coeffs { vec4 radiance[9]; vec4 irradiance[9]; };
uniform int uGroups;
uniform float uWindow[3];  // per-band window factor (1 when off)
uniform float uBlend;      // temporal smoothing: the new sums' weight, 1 - exp(-dt / tau) (1: none)
uniform vec3 uOffset[9];   // added to the sums

void main() {
    uint k = gl_LocalInvocationID.x;
    vec3 s = vec3(0.0);
    for (int g = 0; g < uGroups; ++g) s += partials[uint(g) * 9u + k].rgb;
    s += uOffset[k];
    int band = k == 0u ? 0 : (k < 4u ? 1 : 2);
    const float A[3] = float[3](3.14159265358979, 2.09439510239320, 0.78539816339745);
    vec3 L = mix(radiance[k].rgb, s, uBlend);
    radiance[k] = vec4(L, 0.0);
    irradiance[k] = vec4(L * A[band] * uWindow[band], 0.0);
}
