#include "arlight/sh/Irradiance.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>

#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/sh/Projection.h"

namespace arlight::sh {

ShCoeffs convolveCosine(const ShCoeffs& L) {
    ShCoeffs E;
    for (int i = 0; i < 9; ++i)
        E[static_cast<std::size_t>(i)] = L[static_cast<std::size_t>(i)] *
                                         static_cast<float>(COSINE_LOBE[static_cast<std::size_t>(bandOf(i))]);
    return E;
}

glm::vec3 irradianceClosedForm(const ShCoeffs& L, const glm::vec3& n) {
    // R&H's equation 13. Our nine functions have exactly their polynomial forms (x, y, z, xy, yz,
    // 3z^2 - 1, xz, x^2 - y^2), so the formula applies to our coefficients as written.
    const float c1 = 0.429043f, c2 = 0.511664f, c3 = 0.743125f, c4 = 0.886227f, c5 = 0.247708f;
    const float x = n.x, y = n.y, z = n.z;
    return c1 * L[8] * (x * x - y * y) + c3 * L[6] * z * z + c4 * L[0] - c5 * L[6] +
           2.0f * c1 * (L[4] * x * y + L[7] * x * z + L[5] * y * z) +
           2.0f * c2 * (L[3] * x + L[1] * y + L[2] * z);
}

std::array<double, 3> lanczosFactors(double w) {
    if (!(w > 0.0)) throw Error("SH window width must be positive");
    std::array<double, 3> f{1.0, 0.0, 0.0};
    for (int l = 1; l < 3; ++l) {
        const double x = PI * l / w;
        f[static_cast<std::size_t>(l)] = l >= w ? 0.0 : std::sin(x) / x;
    }
    return f;
}

ShCoeffs windowed(const ShCoeffs& c, double w) {
    const auto f = lanczosFactors(w);
    ShCoeffs out = c;
    for (int i = 0; i < 9; ++i)
        out[static_cast<std::size_t>(i)] *= static_cast<float>(f[static_cast<std::size_t>(bandOf(i))]);
    return out;
}

float minimumIrradiance(const ShCoeffs& E) {
    float m = INFINITY;
    const int n = 48;
    for (int i = 0; i < n * n; ++i) {
        const glm::vec3 v = evaluate(E, uniformSampleDirection(i, n));
        m = std::min({m, v.r, v.g, v.b});
    }
    return m;
}

double autoWindow(const ShCoeffs& L) {
    if (minimumIrradiance(convolveCosine(L)) >= 0.0f) return 0.0;
    // Smaller w smooths more; the minimum grows monotonically as w falls for the bands used here.
    double lo = 1.0, hi = 64.0;  // w = 1 keeps band 0 alone: never negative for a non-negative probe
    for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (minimumIrradiance(convolveCosine(windowed(L, mid))) >= 0.0f)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

envmap::EnvMap evaluateMap(const ShCoeffs& E, envmap::Projection p, int size) {
    const glm::ivec2 dims = envmap::imageSizeFor(p, size);
    ImageRGB img(dims.x, dims.y, glm::vec3(0.0f));
    envmap::EnvMap shape(img, p);
    for (int y = 0; y < dims.y; ++y)
        for (int x = 0; x < dims.x; ++x) {
            glm::vec3 d;
            if (shape.texelDirection(x, y, d)) img.at(x, y) = glm::max(evaluate(E, d), glm::vec3(0.0f));
        }
    return envmap::EnvMap(std::move(img), p);
}

}  // namespace arlight::sh
