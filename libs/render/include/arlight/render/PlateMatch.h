#pragma once
// The automatic intensity match of the probe to the plate (environment intensity "auto").
//
// A photograph and a light probe of the same place record the same radiance up to the camera's exposure:
// plate pixel = k * radiance, with k unknown (shutter, aperture, ISO, white-balance gain apart, the same
// for all channels). The match assumes the world the plate shows is distant enough that the probe sees
// it in the same directions as the camera (the probe's own assumption), and that the plate's decoding
// (sRGB, or a linear EXR) undoes the camera's response. Then every plate pixel gives an estimate of k:
// its luminance over the probe's luminance in the direction of that pixel's ray. The estimate is the
// geometric mean over the pixels that say something: neither clipped (a channel at 250/255 or more) nor
// nearly black (luminance under 2/255 encoded), with a probe radiance above 0. The geometric mean of
// ratios is the ratio of the log-averages, Reinhard's measure of a scene's key: the match makes the probe
// as bright, on average in stops, as the plate where both see the same directions.
//
// Near surfaces break the assumption by parallax (a table the camera looks down on is, from the probe,
// the floor under it), so the factor is only as good as the plate's share of distant, or similar, surfaces.
//
// The colour match: over the same pixels, the 3 x 3 linear map M from the probe's colour to the plate's
// (least squares, each pixel weighted by 1 / its luminance^2, so that every pixel counts by its relative
// error) is read as the camera's white balance and saturation, the form
//   C(x) = (1 - s) lum(G x) (1, 1, 1) + s G x,   G = diag(gains), lum(gains) = 1,
// whose columns are M's: M_ij = k g_j ((1 - s) l_j + s [i = j]), l the Rec.709 luminance weights. A
// greyscale plate gives s = 0 (a grey object); a plate in the probe's colours gives G = 1, s = 1.

#include "arlight/core/Image.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/render/Camera.h"

namespace arlight::render {

struct PlateMatch {
    float factor = 1.0f;      ///< k: multiply the probe's radiance by it (1 when no pixel counted)
    int samples = 0;          ///< pixels that counted
    float spread = 0.0f;      ///< standard deviation of log2 of the per-pixel ratios, in stops
    glm::vec3 gains{1.0f};    ///< white balance: the camera's gain per channel, luminance 1
    float saturation = 1.0f;  ///< the camera's saturation against the probe's (0: greyscale)
};

/// k for a plate (linear RGBA, the camera's frame) seen by `camera`, the probe `env` rotated by
/// `rotation` radians about +Y (EnvironmentSettings::rotation). Samples at most `maxSamples` pixels on a
/// regular grid.
PlateMatch matchPlate(const ImageRGBA& plate, const Camera& camera, const envmap::EnvMap& env, float rotation,
                      int maxSamples = 65536);

}  // namespace arlight::render
