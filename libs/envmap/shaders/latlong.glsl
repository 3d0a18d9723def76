// The lat-long convention of envmap/Projection.h (shared by every module that reads a lat-long map).
const float PI = 3.14159265358979323846;

// u = 0.5 + atan2(d.z, d.x) / (2 pi), v = acos(d.y) / pi (row 0 = +Y, uploaded top row first).
vec2 latlongUv(vec3 d) {
    return vec2(0.5 + atan(d.z, d.x) / (2.0 * PI), acos(clamp(d.y, -1.0, 1.0)) / PI);
}

vec3 latlongDirection(vec2 uv) {
    float phi = 2.0 * PI * (uv.x - 0.5), theta = PI * uv.y;
    return vec3(sin(theta) * cos(phi), cos(theta), sin(theta) * sin(phi));
}
