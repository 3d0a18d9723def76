#pragma once
// Environment map projections: how a direction of the sphere maps to a point of an image.
//
// Conventions (world: right-handed, +Y up, the camera looks down -Z). Image coordinates (u, v) are in
// [0, 1]^2, u across to the right, v down (row 0 at the top). Directions are unit vectors pointing
// *away* from the centre (the direction light arrives from).
//
// - LatLong (equirectangular): u = 0.5 + atan2(d.z, d.x) / (2 pi), v = acos(d.y) / pi.
//   Row 0 is the zenith (+Y), the bottom row the nadir (-Y). The image centre (u, v) = (0.5, 0.5)
//   faces +X; u = 0.75 faces +Z, u = 0.25 faces -Z, and the left/right edges face -X.
// - MirrorBall: an orthographic photo of a mirrored sphere filling the square image, taken by a
//   camera on +Z looking down -Z (Debevec's light probe image). With x = 2u - 1, y = 1 - 2v and
//   normal n = (x, y, sqrt(1 - x^2 - y^2)), the direction is the reflection of -Z about n:
//   d = (2 n.z x, 2 n.z y, 2 n.z^2 - 1). The centre shows +Z (behind the camera), the rim shows -Z.
//   Solid angle per unit image area is exactly 4 (in x, y units).
// - Angular (Debevec's angular map): the centre faces -Z; the distance r = sqrt(x^2 + y^2) from the
//   centre is proportional to the angle from -Z: theta = pi r, d = (x/r sin theta, y/r sin theta,
//   -cos theta). The rim (r = 1) is +Z.
// - Cube faces, as seen from *inside* the cube, each with a right and an up vector:
//     +X: right +Z, up +Y     -X: right -Z, up +Y     -Z: right +X, up +Y     +Z: right -X, up +Y
//     +Y: right +X, up +Z     -Y: right +X, up -Z
//   A face point (s, t) in [0, 1]^2 (t down) is the direction forward + (2s - 1) right + (1 - 2t) up.
// - HorizontalCross (4 x 3 faces): middle row -X, -Z, +X, +Z; +Y above -Z and -Y below it.
// - VerticalCross (3 x 4 faces): +Y on top; -X, -Z, +X; then -Y; then +Z at the bottom, rotated by
//   180 degrees (right -X -> +X, up +Y -> -Y), as it folds on from -Y.
// Cross cells that hold no face are outside the map (solid angle 0).

#include <array>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace arlight::envmap {

enum class Projection { LatLong, MirrorBall, Angular, HorizontalCross, VerticalCross };

/// Cube face order used everywhere: +X, -X, +Y, -Y, +Z, -Z.
enum class CubeFace { PosX = 0, NegX, PosY, NegY, PosZ, NegZ };

/// File-name tag of a face ("px", "nx", "py", "ny", "pz", "nz").
std::string_view cubeFaceTag(CubeFace face);

/// Name used on the command line ("latlong", "mirrorball", "angular", "hcross", "vcross").
std::string_view projectionName(Projection p);
/// Parses a projection name (also "cross" = hcross); returns false if unknown.
bool parseProjection(std::string_view name, Projection& out);

/// Parses "auto" (nothing: guess from the image) or a projection name; throws Error naming `what`
/// (an option or key) for an unknown name.
std::optional<Projection> parseProjectionOrAuto(std::string_view name, std::string_view what);

/// Image width : height of a projection (2:1, 1:1, 1:1, 4:3, 3:4).
glm::ivec2 projectionAspect(Projection p);

/// Maps a unit direction to image coordinates (u, v) in [0, 1]^2.
glm::vec2 directionToUv(Projection p, const glm::vec3& d);

/// Maps image coordinates to a unit direction; returns false where (u, v) lies outside the map
/// (outside the sphere's disc, or on an empty cross cell).
bool uvToDirection(Projection p, const glm::vec2& uv, glm::vec3& d);

/// Direction for face point (s, t) in [0, 1]^2 of a cube face (see the face table above).
glm::vec3 cubeFaceDirection(CubeFace face, float s, float t);
/// Face and face point (s, t) of a direction.
CubeFace directionToCubeFace(const glm::vec3& d, float& s, float& t);
/// Right and up vectors of a face as seen from inside.
void cubeFaceBasis(CubeFace face, glm::vec3& forward, glm::vec3& right, glm::vec3& up);

}  // namespace arlight::envmap
