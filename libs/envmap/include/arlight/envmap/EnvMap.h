#pragma once
// EnvMap: an environment (radiance by direction) stored as one image in one of the projections of
// Projection.h. Radiance is linear Rec.709 in the probe's own units.

#include <filesystem>
#include <optional>

#include "arlight/core/Image.h"
#include "arlight/envmap/Projection.h"

namespace arlight::envmap {

class EnvMap {
  public:
    EnvMap() = default;
    /// Wraps an image in a projection; throws Error if the image is empty.
    EnvMap(ImageRGB image, Projection projection);

    /// The projection of the image.
    Projection projection() const { return mProjection; }
    /// The radiance image.
    const ImageRGB& image() const { return mImage; }
    /// Width of the image in texels.
    int width() const { return mImage.width(); }
    /// Height of the image in texels.
    int height() const { return mImage.height(); }

    /// Direction through the centre of texel (x, y); false for texels outside the map.
    bool texelDirection(int x, int y, glm::vec3& d) const;
    /// Exact solid angle (steradians) of texel (x, y); 0 outside the map. Sums to 4 pi over the image.
    double texelSolidAngle(int x, int y) const;
    /// Bilinearly interpolated radiance arriving from direction d (any length but 0). Lat-long wraps
    /// across its left/right edges; cube faces clamp at their edges.
    glm::vec3 sample(const glm::vec3& d) const;

    /// This environment turned by `radians` about +Y: the result seen along d is this one seen along
    /// rotateY(d, -radians). Lat-long keeps its size; others too.
    EnvMap rotatedY(float radians) const;
    /// Resamples into another projection. `size` is the width for lat-long (height = size / 2), the
    /// side for mirror ball and angular, and the face side for crosses. Each output texel averages a
    /// grid of samples that covers its footprint, so shrinking does not alias.
    EnvMap convert(Projection to, int size) const;
    /// The natural size parameter of this map for convert() (width, side or face side).
    int sizeParameter() const;

    /// Integral of radiance over the sphere (per channel), sum of texel radiance x solid angle.
    glm::dvec3 integral() const;

  private:
    ImageRGB mImage;
    Projection mProjection = Projection::LatLong;
};

/// Guesses the projection from the aspect ratio: 2:1 lat-long, 4:3 and 3:4 crosses, 1:1 mirror ball
/// (the paper's light probe). Returns nothing for other ratios.
std::optional<Projection> guessProjection(int width, int height);

/// Loads an environment. `projection` may be empty (guessed from the aspect ratio). A path holding
/// "{face}" is a set of six face files, px/nx/py/ny/pz/nz, each as seen from inside the cube; they are
/// assembled into a horizontal cross. Throws Error naming the file on bad input.
EnvMap loadEnvMap(const std::filesystem::path& path, std::optional<Projection> projection = std::nullopt);

/// Saves an environment image (EXR/HDR/PNG by extension); a path with "{face}" writes six face files.
void saveEnvMap(const std::filesystem::path& path, const EnvMap& env);

/// Image size for a projection and size parameter (see EnvMap::convert).
glm::ivec2 imageSizeFor(Projection p, int size);

}  // namespace arlight::envmap
