#include "arlight/envmap/Synthetic.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "arlight/core/Error.h"
#include "arlight/core/Math.h"

namespace arlight::envmap {

EnvMap sunAndSky(const SunAndSky& s) {
    if (s.width < 4 || s.width % 2) throw Error("synthetic probe: width must be even and at least 4");
    for (const Sun& sun : s.suns)
        if (std::abs(glm::length(sun.direction) - 1.0f) > 1e-3f)
            throw Error("synthetic probe: a sun direction must be a unit vector");
    const int w = s.width, h = w / 2, n = std::max(1, s.supersampling);
    ImageRGB img(w, h);
    auto direction = [&](double x, double y) {
        const double phi = TWO_PI * (x / w - 0.5), theta = PI * y / h;
        return glm::dvec3(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            glm::vec3 value = y < h / 2 ? s.skyRadiance : s.groundRadiance;
            const glm::dvec3 c = direction(x + 0.5, y + 0.5);
            for (const Sun& sun : s.suns) {
                if (sun.halfAngle <= 0.0) continue;
                const glm::dvec3 sd(sun.direction);
                // Texels a few rows from the disc's edge or nearer are supersampled.
                if (glm::dot(c, sd) < std::cos(std::min(PI, sun.halfAngle + 4.0 * PI / h))) continue;
                // Coverage: n columns across the texel in phi; along each column's meridian the disc is an
                // exact interval of theta (d . sun = a sin(theta) + b cos(theta) = R cos(theta - theta*)),
                // measured by area (cos theta) within the texel's row.
                const double cosSun = std::cos(sun.halfAngle),
                             sunTheta = std::acos(std::clamp(sd.y, -1.0, 1.0));
                const double sunPhi = std::atan2(sd.z, sd.x);
                const double t0 = PI * y / h, t1 = PI * (y + 1) / h, rowArea = std::cos(t0) - std::cos(t1);
                double covered = 0.0;
                for (int i = 0; i < n; ++i) {
                    const double phi = TWO_PI * ((x + (i + 0.5) / n) / w - 0.5);
                    const double a = std::sin(sunTheta) * std::cos(phi - sunPhi), b = std::cos(sunTheta),
                                 r = std::hypot(a, b);
                    if (r < cosSun) continue;
                    const double centre = std::atan2(a, b), half = std::acos(std::min(1.0, cosSun / r));
                    const double lo = std::max(t0, centre - half), hi = std::min(t1, centre + half);
                    if (hi > lo) covered += (std::cos(lo) - std::cos(hi)) / rowArea;
                }
                value += (sun.radiance - value) * static_cast<float>(covered / n);
            }
            img.at(x, y) = value;
        }
    return EnvMap(std::move(img), Projection::LatLong);
}

}  // namespace arlight::envmap
