// The sRGB transfer function, as core/Color.h has it on the CPU (linearToSrgb, srgbToLinear).
float srgbEncode(float l) {
    l = clamp(l, 0.0, 1.0);
    return l <= 0.0031308 ? 12.92 * l : 1.055 * pow(l, 1.0 / 2.4) - 0.055;
}
vec3 srgbEncode(vec3 l) {
    return vec3(srgbEncode(l.r), srgbEncode(l.g), srgbEncode(l.b));
}
float srgbDecode(float e) {
    return e <= 0.04045 ? e / 12.92 : pow((e + 0.055) / 1.055, 2.4);
}
