#pragma once
// Deformation: procedural animation of a mesh's vertices (object space), for dynamic-AO demos and tests.
//   twist: rotation about the vertical (+Y) axis through the bounding-box centre by an angle that grows
//          linearly with height, from -amount/2 at the bottom to +amount/2 at the top;
//   bend:  the mesh bent in its XY plane around an axis parallel to Z, so that its top turns by
//          `amount` relative to its bottom (a circular arc; straight at amount 0).
// Both are scaled by sin(2 pi t / period), so the motion loops. Normals are recomputed (area-weighted).

#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "arlight/io/Mesh.h"

namespace arlight::render {

enum class DeformKind { None, Twist, Bend };

struct Deformation {
    DeformKind kind = DeformKind::None;
    float amount = 0.0f;  ///< radians, peak
    float period = 2.0f;  ///< seconds
};

/// Parses "none" | "twist" | "bend"; throws Error.
DeformKind parseDeformKind(const std::string& text);

/// The rest mesh deformed at time t (seconds): positions and normals, same vertex order and count.
void deform(const io::Mesh& rest, const Deformation& d, float t, std::vector<glm::vec3>& positions,
            std::vector<glm::vec3>& normals);

}  // namespace arlight::render
