#pragma once
// Real spherical harmonics to band 2 (9 functions), after Ramamoorthi & Hanrahan, "An Efficient
// Representation for Irradiance Environment Maps" (SIGGRAPH 2001), in arlight's world axes (+Y up).
//
// Orthonormal, no Condon-Shortley sign, index l (l + 1) + m:
//   Y00 = 0.282095;  Y1-1 = 0.488603 y;  Y10 = 0.488603 z;  Y11 = 0.488603 x;
//   Y2-2 = 1.092548 xy;  Y2-1 = 1.092548 yz;  Y20 = 0.315392 (3 z^2 - 1);  Y21 = 1.092548 xz;
//   Y22 = 0.546274 (x^2 - y^2).
// Coefficients are stored as ShCoeffs = std::array<glm::vec3, 9> (one RGB triple per function).

#include <array>
#include <glm/vec3.hpp>

namespace arlight::sh {

/// Nine RGB coefficients, index l (l + 1) + m.
using ShCoeffs = std::array<glm::vec3, 9>;

/// Band l of coefficient index i (0, 1, 1, 1, 2, 2, 2, 2, 2).
constexpr int bandOf(int i) {
    return i == 0 ? 0 : (i < 4 ? 1 : 2);
}

/// The nine basis functions at unit direction d.
std::array<float, 9> basis(const glm::vec3& d);
/// The nine basis functions in double precision.
std::array<double, 9> basisD(double x, double y, double z);

/// Clamped-cosine convolution factors A_l (pi, 2 pi / 3, pi / 4).
constexpr std::array<double, 3> COSINE_LOBE = {3.14159265358979323846, 2.0 * 3.14159265358979323846 / 3.0,
                                               3.14159265358979323846 / 4.0};

/// Sum of c_i Y_i(d): the function the coefficients represent, at direction d.
glm::vec3 evaluate(const ShCoeffs& c, const glm::vec3& d);

/// Coefficients of the same function rotated by `radians` about +Y (as EnvMap::rotatedY).
ShCoeffs rotateY(const ShCoeffs& c, float radians);

}  // namespace arlight::sh
