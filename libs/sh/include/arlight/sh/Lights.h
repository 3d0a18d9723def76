#pragma once
// Lights extracted from a light probe: its small bright sources (sun, lamps, windows) as spherical caps,
// and the residual probe without them, so that nine SH coefficients only carry what they can represent.
//
// Extraction (lat-long; other projections are converted first):
//   1. Threshold: texels whose luminance exceeds `threshold` times the probe's mean luminance (solid-angle
//      weighted; automatic: of 2, 3, 4, 6, 8, 12, 16 and 32, and no lights at all, the one whose irradiance
//      is closest to the probe's cosine integral at 576 normals, searched on a copy at most 512 texels wide).
//   2. Connected regions on the sphere (8-neighbourhood; the lat-long seam wraps; every texel of the top
//      and bottom rows touches the texel half a turn away on the same row, across the pole).
//   3. Each region's fill: the mean radiance of the ring of texels around it. The residual keeps, inside
//      the region, min(original, fill) per channel, and the light takes the rest, so residual + lights
//      integrate to the original exactly (up to rounding).
//   4. The light: power P = sum (original - residual) * solid angle (RGB; the irradiance it gives a surface
//      facing it, for a small source), direction = the luminance-weighted mean direction, solid angle
//      Omega = (sum dL dw)^2 / sum dL^2 dw over the luminance excess dL (the "participation ratio": the
//      exact area of a uniform source, robust to antialiased or blurred edges), radiance P / Omega,
//      half-angle from Omega = 2 pi (1 - cos half-angle).
//   5. Regions are kept brightest first (by luminance power), up to `maxLights`, while a region holds at
//      least `minShare` of the probe's total luminance power and subtends at most `maxSolidAngle`.
// Irradiance from a cap of half-angle s centred at angle t from the normal (Snyder 1996; the form of
// Lagarde & de Rousiers, "Moving Frostbite to PBR", 2014, eq. 38): pi sin^2 s cos t * L while the cap is
// above the horizon (t <= pi/2 - s), 0 below (t >= pi/2 + s), and the horizon-clipped closed form between.

#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "arlight/envmap/EnvMap.h"
#include "arlight/sh/Basis.h"

namespace arlight::sh {

/// One extracted light: a spherical cap of uniform radiance.
struct Light {
    glm::vec3 direction{0.0f, 1.0f, 0.0f};  ///< unit, world (probe) axes, toward the light
    double solidAngle = 0.0;                ///< steradians
    glm::vec3 radiance{0.0f};               ///< probe units (power / solidAngle)
    glm::dvec3 power{0.0};                  ///< integral of radiance over the light's solid angle (RGB)
    int texels = 0;                         ///< texels of the region
    /// Half-angle of the cap (radians).
    double halfAngle() const;
};

/// Extraction parameters; the defaults are automatic.
struct LightOptions {
    int maxLights = 8;           ///< at most this many lights (0: none)
    float threshold = 0.0f;      ///< times the mean luminance; <= 0: automatic (the best of 2 .. 32)
    float minShare = 0.01f;      ///< a light holds at least this share of the total luminance power
    float maxSolidAngle = 0.5f;  ///< steradians; larger bright regions stay in the residual
};

/// Parses the --lights / scene "lights" setting: "off" (none), "auto" (the defaults) or a count N >= 0;
/// throws Error naming `what` otherwise.
LightOptions parseLights(const std::string& text, const std::string& what = "--lights");

/// The lights and the probe without them.
struct LightExtraction {
    std::vector<Light> lights;  ///< brightest first
    envmap::EnvMap residual;    ///< lat-long, the probe's size (converted if it was not lat-long)
    float threshold = 0.0f;     ///< luminance threshold used (probe units)
};

/// Finds the probe's small bright sources; throws Error on bad options.
LightExtraction extractLights(const envmap::EnvMap& env, const LightOptions& options = {});

/// Irradiance (probe units) at unit normal n from one light (a cap; horizon-clipped).
glm::vec3 capIrradiance(const Light& light, const glm::vec3& n);

/// The diffuse irradiance the renderer uses: the residual's nine irradiance coefficients (clamped at 0)
/// plus each light's cap irradiance.
glm::vec3 irradianceWithLights(const ShCoeffs& residualIrradiance, const std::vector<Light>& lights,
                               const glm::vec3& n);

}  // namespace arlight::sh
