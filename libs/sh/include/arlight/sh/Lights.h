#pragma once
// Lights extracted from a light probe: its small bright sources (sun, lamps, windows) as spherical caps,
// and the residual probe without them, so that nine SH coefficients only carry what they can represent.
//
// Extraction (lat-long; other projections are converted first):
//   1. Threshold: texels whose luminance exceeds `threshold` times the probe's mean luminance (solid-angle
//      weighted). Automatic: of 2, 3, 4, 6, 8, 12, 16 and 32, and no lights at all, each scored by how close
//      its irradiance (below) is to the probe's cosine integral at 576 normals, searched on a copy at most
//      512 texels wide; the highest threshold within 10% of the best score wins (fewer, smaller lights for
//      the same irradiance: sharper and cheaper shadows).
//   2. Connected regions on the sphere (8-neighbourhood; the lat-long seam wraps; every texel of the top
//      and bottom rows touches the texel half a turn away on the same row, across the pole). Regions do
//      not cross the horizon: a window and the floor it lights reach different surfaces.
//   3. Each region's fill: the mean radiance of the ring of texels around it. The residual keeps, inside
//      the region, min(original, fill) per channel, and the light takes the rest, so residual + lights
//      integrate to the original exactly (up to rounding).
//   4. The light: power P = sum (original - residual) * solid angle (RGB; the irradiance it gives a surface
//      facing it, for a small source), direction = the luminance-weighted mean direction, solid angle
//      Omega = (sum dL dw)^2 / sum dL^2 dw over the luminance excess dL (the "participation ratio": the
//      exact area of a uniform source, robust to antialiased or blurred edges), radiance P / Omega,
//      half-angle from Omega = 2 pi (1 - cos half-angle).
//      A region is a light only if it is centred on itself: the texel at the light's direction, or one of
//      its 8 neighbours, belongs to the region (two sources joined by a thin bright bridge, or a crescent,
//      are not a cap between them; they stay in the residual).
//   5. Regions are kept brightest first (by luminance power), up to `maxLights`, while a region holds at
//      least `minShare` of the probe's total luminance power and its cap subtends at most `maxSolidAngle`.
//      Each kept light carries its shape: kShapeSamples directions, each an equal share of the region's
//      luminance power above its fill (the quantiles of the region's texels, in their order), so that what
//      needs the light as it is (a window's shadow on the ground: render's GroundReceiver) need not take
//      the cap for it.
//   6. The caps' mismatch: the SH projection of the light the regions gave up minus the projection of the
//      caps that replace it (`capMismatch`, bands 0 to 2). Added to the residual's projection, SH9 keeps the
//      probe's own bands 0 to 2 exactly, and a cap changes only the bands above them: a bright region that
//      is not a uniform disc (a sky's bright zenith) is not forced into a cap's shape.
// Diffuse irradiance is then SH9(residual + mismatch) + the caps' exact irradiance: the error is the
// residual's truncation above band 2 plus the difference between the region's and the cap's bands 4 and up
// (the clamped cosine has no band 3).
// Irradiance from a cap of half-angle s centred at angle t from the normal (Snyder 1996; the form of
// Lagarde & de Rousiers, "Moving Frostbite to PBR", 2014, eq. 38): pi sin^2 s cos t * L while the cap is
// above the horizon (t <= pi/2 - s), 0 below (t >= pi/2 + s), and the horizon-clipped closed form between.

#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "arlight/envmap/EnvMap.h"
#include "arlight/sh/Band4.h"
#include "arlight/sh/Basis.h"

namespace arlight::sh {

/// One extracted light: a spherical cap of uniform radiance.
struct Light {
    glm::vec3 direction{0.0f, 1.0f, 0.0f};  ///< unit, world (probe) axes, toward the light
    double solidAngle = 0.0;                ///< steradians
    glm::vec3 radiance{0.0f};               ///< probe units (power / solidAngle)
    glm::dvec3 power{0.0};                  ///< integral of radiance over the light's solid angle (RGB)
    int texels = 0;                         ///< texels of the region
    /// The region as it is (step 5): directions (probe axes), each 1 / size() of its luminance power. Empty
    /// for a light not extracted from a probe (the cap stands in for it).
    std::vector<glm::vec3> shape;
    /// Half-angle of the cap (radians).
    double halfAngle() const;
};

/// Directions in a light's shape (Light::shape).
inline constexpr int kShapeSamples = 256;

/// Extraction parameters; the defaults are automatic.
struct LightOptions {
    int maxLights = 8;           ///< at most this many lights (0: none)
    float threshold = 0.0f;      ///< times the mean luminance; <= 0: automatic (the best of 2 .. 32)
    float minShare = 0.01f;      ///< a light holds at least this share of the total luminance power
    float maxSolidAngle = 1.0f;  ///< steradians (a half-angle of 33 degrees); wider caps stay in the residual
};

/// Parses the --lights / scene "lights" setting: "off" (none), "auto" (the defaults) or a count N >= 0;
/// throws Error naming `what` otherwise.
LightOptions parseLights(const std::string& text, const std::string& what = "--lights");

/// The lights and the probe without them.
struct LightExtraction {
    std::vector<Light> lights;  ///< brightest first
    envmap::EnvMap residual;    ///< lat-long, the probe's size (converted if it was not lat-long)
    /// Step 6: add it to the residual's SH projection (zero without lights).
    ShCoeffs capMismatch{};
    float threshold = 0.0f;  ///< luminance threshold used (probe units)
};

/// Finds the probe's small bright sources; throws Error on bad options.
LightExtraction extractLights(const envmap::EnvMap& env, const LightOptions& options = {});

/// The residual's radiance coefficients as the lights' irradiance expects them: `residualProjection` (the
/// residual's SH projection, any method) plus an extraction's `capMismatch`.
ShCoeffs withCapMismatch(const ShCoeffs& residualProjection, const ShCoeffs& capMismatch);

/// The SH projection of one light (a cap of uniform radiance), bands 0 to 2, in closed form: the cap's
/// zonal coefficients rotated to its direction.
ShCoeffs capProjection(const Light& light);

/// Irradiance (probe units) at unit normal n from one light (a cap; horizon-clipped).
glm::vec3 capIrradiance(const Light& light, const glm::vec3& n);

/// The residual's diffuse irradiance as the renderer takes it: the nine coefficients of its exact projection
/// with the caps' mismatch, and its band 4 (Band4.h), convolved with the clamped cosine.
Irradiance residualIrradiance(const LightExtraction& extraction);

/// The diffuse irradiance the renderer uses: the residual's irradiance (its nine coefficients with the caps'
/// mismatch, and its band 4: Band4.h; clamped at 0) plus each light's cap irradiance.
glm::vec3 irradianceWithLights(const Irradiance& residualIrradiance, const std::vector<Light>& lights,
                               const glm::vec3& n);

}  // namespace arlight::sh
