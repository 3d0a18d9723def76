#pragma once
// Synthetic light probes with known content, for tests, benchmarks and ground truth: a sky, a ground and
// disc suns of given sizes and radiances, antialiased by each texel's covered area.

#include <glm/vec3.hpp>
#include <vector>

#include "arlight/envmap/EnvMap.h"

namespace arlight::envmap {

/// A uniform disc on the sphere.
struct Sun {
    glm::vec3 direction{0.0f, 1.0f, 0.0f};  ///< unit, toward the sun
    double halfAngle = 0.0;                 ///< radians
    glm::vec3 radiance{0.0f};               ///< replaces the sky or ground behind it
};

/// A sky over the upper hemisphere (y > 0), a ground below, and disc suns (a later sun covers an earlier).
struct SunAndSky {
    int width = 1024;  ///< lat-long width (height width / 2: the horizon is a row edge)
    std::vector<Sun> suns;
    glm::vec3 skyRadiance{1.0f};
    glm::vec3 groundRadiance{1.0f};
    int supersampling =
        8;  ///< n columns per texel near a sun's edge, each covered exactly along its meridian
};

/// The probe, lat-long; throws Error on an odd width or one below 4, or a non-unit sun direction.
EnvMap sunAndSky(const SunAndSky& s);

}  // namespace arlight::envmap
