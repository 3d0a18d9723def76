#pragma once
// The exact projection's texel loop, shared by bands 0 to 2 (Projection.cpp) and band 4 (Band4.cpp).

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <vector>

#include "arlight/core/Parallel.h"
#include "arlight/envmap/EnvMap.h"

namespace arlight::sh::detail {

/// Sum over every texel of its radiance times its exact solid angle times basis(x, y, z) (nine functions,
/// double precision): rows in parallel, each into its own partial sum, then a fixed-order reduction
/// (deterministic). With `below`, directions below the horizon (y < 0) take that radiance instead.
template <class Basis>
std::array<glm::vec3, 9> projectTexels(const envmap::EnvMap& env, Basis&& basis,
                                       const std::optional<glm::vec3>& below = std::nullopt) {
    const int H = env.height(), W = env.width();
    std::vector<std::array<glm::dvec3, 9>> rows(static_cast<std::size_t>(H));
    parallelFor(H, [&](std::int64_t yy) {
        const int y = static_cast<int>(yy);
        std::array<glm::dvec3, 9> s{};
        for (int x = 0; x < W; ++x) {
            glm::vec3 d;
            if (!env.texelDirection(x, y, d)) continue;
            const glm::vec3 radiance = below && d.y < 0.0f ? *below : env.image().at(x, y);
            const glm::dvec3 l = glm::dvec3(radiance) * env.texelSolidAngle(x, y);
            const std::array<double, 9> b = basis(d.x, d.y, d.z);
            for (std::size_t k = 0; k < 9; ++k) s[k] += l * b[k];
        }
        rows[static_cast<std::size_t>(y)] = s;
    });
    std::array<glm::dvec3, 9> sum{};
    for (const auto& r : rows)
        for (std::size_t k = 0; k < 9; ++k) sum[k] += r[k];
    std::array<glm::vec3, 9> out;
    for (std::size_t k = 0; k < 9; ++k) out[k] = glm::vec3(sum[k]);
    return out;
}

}  // namespace arlight::sh::detail
