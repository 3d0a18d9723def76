#pragma once
// Irradiance from SH radiance coefficients (Ramamoorthi & Hanrahan 2001): E_lm = A_l L_lm with the
// clamped-cosine factors A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4, and E(n) = sum E_lm Y_lm(n).
// A Lambertian surface of albedo rho then has outgoing radiance rho / pi * E(n).
// Deringing (Sloan, "Stupid Spherical Harmonics (SH) Tricks", GDC 2008): multiplying band l by the
// Lanczos sigma factor sinc(pi l / w) trades sharpness for fewer negative lobes under a small sun.

#include "arlight/envmap/EnvMap.h"
#include "arlight/sh/Basis.h"

namespace arlight::sh {

/// Irradiance coefficients E_lm = A_l L_lm.
ShCoeffs convolveCosine(const ShCoeffs& radiance);

/// Irradiance (W/m^2 in probe units) at unit normal n from irradiance coefficients.
inline glm::vec3 irradiance(const ShCoeffs& irradianceCoeffs, const glm::vec3& n) {
    return evaluate(irradianceCoeffs, n);
}

/// Ramamoorthi & Hanrahan's closed form (their c1..c5) from *radiance* coefficients; the same value as
/// irradiance(convolveCosine(L), n), written independently (used to cross-check).
glm::vec3 irradianceClosedForm(const ShCoeffs& radiance, const glm::vec3& n);

/// Lanczos sigma factors of bands 0, 1, 2 for window width w (> 0): sinc(pi l / w), 0 for l >= w.
std::array<double, 3> lanczosFactors(double w);

/// Applies the Lanczos window of width w (> 0) to any coefficients: band l scaled by sinc(pi l / w).
ShCoeffs windowed(const ShCoeffs& c, double w);

/// The largest window width in [1, 64] for which the irradiance is non-negative in every direction
/// (tested on a dense sphere sampling); returns 0 when no window is needed.
double autoWindow(const ShCoeffs& radiance);

/// Smallest irradiance value (over channels and a dense set of directions) of irradiance coefficients.
float minimumIrradiance(const ShCoeffs& irradianceCoeffs);

/// Any coefficients evaluated at every texel of a map of projection p (size as EnvMap::convert), clamped
/// at 0: radiance coefficients give the band-limited environment, irradiance ones the DIEM.
envmap::EnvMap evaluateMap(const ShCoeffs& coeffs, envmap::Projection p, int size);

/// The diffuse irradiance environment map (DIEM): E(n) stored per texel of any projection
/// (size as EnvMap::convert).
inline envmap::EnvMap diffuseIrradianceMap(const ShCoeffs& irradianceCoeffs, envmap::Projection p, int size) {
    return evaluateMap(irradianceCoeffs, p, size);
}

}  // namespace arlight::sh
