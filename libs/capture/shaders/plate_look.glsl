// The plate's look on the layers (capture::PlateLook, PlateLook.cpp on the CPU): the camera's colour and
// saturation, and the test for a pixel the layers leave as it is.
uniform vec3 uGains;
uniform float uSaturation;
uniform float uObjectScale;

const float kNone = 1e-6;

float luminance(vec3 c) {
    return dot(c, vec3(0.2126, 0.7152, 0.0722));
}

vec3 saturate(vec3 c) {
    float l = luminance(c);
    return vec3(l) + uSaturation * (c - vec3(l));
}

// The object's colour as the camera saw it (premultiplied), and the shadow ratio desaturated alike.
vec4 lookObject(vec4 o) {
    return vec4(saturate(uGains * (o.rgb * uObjectScale)), o.a);
}
vec3 lookRatio(vec3 r) {
    return saturate(r);
}

// No coverage, no colour, a ratio of 1: the plate's own pixel.
bool untouched(vec4 o, vec3 r) {
    return o.a < kNone && all(lessThan(abs(o.rgb), vec3(kNone))) && all(lessThan(abs(r - 1.0), vec3(kNone)));
}
