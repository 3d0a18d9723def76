#pragma once
// Band 4 of the real spherical harmonics (l = 4, m = -4..4; orthonormal, no Condon-Shortley sign, the same
// axes as Basis.h's bands 0 to 2): what nine coefficients leave out of the diffuse irradiance. The clamped
// cosine's band 3 factor is zero (every odd band above 1 is), and band 4's is A_4 = -pi / 24, so SH9's
// irradiance plus band 4's is the irradiance to band 5. The probes' residual after the lights holds what
// SH9 cuts off (forest.exr: 2.50% of error with SH9, 0.83% with band 4 added; docs/lights.md).
//
//   Y4-4 = 3/4 sqrt(35/pi) xy (x^2 - y^2)          Y41 = 3/4 sqrt(5/(2 pi)) xz (7 z^2 - 3)
//   Y4-3 = 3/4 sqrt(35/(2 pi)) (3 x^2 - y^2) yz     Y42 = 3/8 sqrt(5/pi) (x^2 - y^2) (7 z^2 - 1)
//   Y4-2 = 3/4 sqrt(5/pi) xy (7 z^2 - 1)            Y43 = 3/4 sqrt(35/(2 pi)) (x^2 - 3 y^2) xz
//   Y4-1 = 3/4 sqrt(5/(2 pi)) yz (7 z^2 - 3)        Y44 = 3/16 sqrt(35/pi) (x^2 (x^2 - 3 y^2) - y^2 (3 x^2 -
//   y^2)) Y40  = 3/16 sqrt(1/pi) (35 z^4 - 30 z^2 + 3)

#include <array>
#include <glm/vec3.hpp>
#include <optional>

#include "arlight/envmap/EnvMap.h"
#include "arlight/sh/Basis.h"

namespace arlight::sh {

/// Nine RGB coefficients of band 4, index m + 4.
struct Band4 {
    std::array<glm::vec3, 9> c{};
    bool operator==(const Band4&) const = default;
};

/// The clamped cosine's band-4 factor A_4.
inline constexpr double kCosineBand4 = -3.14159265358979323846 / 24.0;

/// The nine band-4 functions at unit direction (x, y, z).
std::array<double, 9> band4Basis(double x, double y, double z);

/// Band 4's radiance coefficients from every texel, weighted by its exact solid angle (as projectExact).
/// With `below`, the directions below the horizon (y < 0) take that radiance instead of the map's (a
/// uniform ground under the probe).
Band4 projectBand4(const envmap::EnvMap& env, const std::optional<glm::vec3>& below = std::nullopt);

/// Band 4's irradiance coefficients, A_4 times the radiance's.
Band4 convolveCosine(const Band4& radiance);

/// Sum of c_m Y_4m(d).
glm::vec3 evaluate(const Band4& coeffs, const glm::vec3& d);

/// The diffuse irradiance to band 4: SH9's irradiance coefficients and band 4's (band 3's are zero).
struct Irradiance {
    ShCoeffs bands02{};
    Band4 band4{};
    // (Implicit from SH9 alone: band 4 zero, the irradiance SH9 gives.)
    Irradiance(const ShCoeffs& sh9, const Band4& b4 = {}) : bands02(sh9), band4(b4) {}  // NOLINT
    /// E(n) at unit normal n (environment axes), clamped at 0.
    glm::vec3 at(const glm::vec3& n) const;
};

}  // namespace arlight::sh
