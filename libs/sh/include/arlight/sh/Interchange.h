#pragma once
// SH lighting in ARCore's convention (LightEstimate.getEnvironmentalHdrAmbientSphericalHarmonics, and
// Filament's, which ARCore follows): 27 floats, nine RGB triples in the order 00, 1-1, 10, 11, 2-2, 2-1,
// 20, 21, 22 (our order, sh/Basis.h), radiance coefficients (not yet convolved), in ARCore's world frame
// (+Y up, right-handed, -Z forward: ours). The basis differs by the Condon-Shortley phase: ARCore's
// functions with odd m carry a factor -1 (Y_1,-1 = -0.488603 y, Y_1,1 = -0.488603 x, Y_2,-1 = -1.092548 yz,
// Y_2,1 = -1.092548 xz), so
//   ours[k] = s_k arcore[k],  s = (+1, -1, +1, -1, +1, -1, +1, -1, +1),
// with no scale. ARCore's HelloAR sample multiplies arcore[k] by Y_k A_l / pi with those signs
// (0.282095, -0.325735, 0.325735, -0.325735, 0.273137, -0.273137, 0.078848, -0.273137, 0.136569) and sums
// against (1, y, z, x, xy, yz, 3z^2 - 1, xz, x^2 - y^2): the diffuse radiance of a white Lambertian
// surface, E(n) / pi in our terms.

#include <array>
#include <filesystem>
#include <span>

#include "arlight/sh/Basis.h"

namespace arlight::sh {

/// Our radiance coefficients in ARCore's 27-float layout.
std::array<float, 27> toArcore(const ShCoeffs& radiance);

/// ARCore's 27 floats as our radiance coefficients; throws Error unless there are 27 finite numbers.
ShCoeffs fromArcore(std::span<const float> coefficients);

/// Reads ARCore SH from a JSON file: a plain array of 27 numbers, or an object with an "arcore" key
/// holding one (what `arlight sh` writes); throws Error naming the file and the problem.
ShCoeffs readArcoreFile(const std::filesystem::path& path);

}  // namespace arlight::sh
