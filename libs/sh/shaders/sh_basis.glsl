// The real SH basis to band 2 of sh/Basis.h (orthonormal, index l(l+1)+m).
void shBasis(vec3 d, out float b[9]) {
    b[0] = 0.282095;
    b[1] = 0.488603 * d.y;
    b[2] = 0.488603 * d.z;
    b[3] = 0.488603 * d.x;
    b[4] = 1.092548 * d.x * d.y;
    b[5] = 1.092548 * d.y * d.z;
    b[6] = 0.315392 * (3.0 * d.z * d.z - 1.0);
    b[7] = 1.092548 * d.x * d.z;
    b[8] = 0.546274 * (d.x * d.x - d.y * d.y);
}

// Band 4 of sh/Band4.h (orthonormal, index m + 4).
void shBand4Basis(vec3 d, out float b[9]) {
    float x2 = d.x * d.x, y2 = d.y * d.y, z2 = d.z * d.z;
    b[0] = 2.503343 * d.x * d.y * (x2 - y2);
    b[1] = 1.770131 * (3.0 * x2 - y2) * d.y * d.z;
    b[2] = 0.946175 * d.x * d.y * (7.0 * z2 - 1.0);
    b[3] = 0.669047 * d.y * d.z * (7.0 * z2 - 3.0);
    b[4] = 0.105786 * (35.0 * z2 * z2 - 30.0 * z2 + 3.0);
    b[5] = 0.669047 * d.x * d.z * (7.0 * z2 - 3.0);
    b[6] = 0.473087 * (x2 - y2) * (7.0 * z2 - 1.0);
    b[7] = 1.770131 * (x2 - 3.0 * y2) * d.x * d.z;
    b[8] = 0.625836 * (x2 * (x2 - 3.0 * y2) - y2 * (3.0 * x2 - y2));
}
