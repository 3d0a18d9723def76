#pragma once
// RendererInspection: what tests and tools read back from a Renderer to hold its GPU passes against the
// CPU references (the prefiltered cube, the SH coefficients, the ambient occlusion, the post chain's
// result) - kept apart from the renderer's own interface.

#include <vector>

#include "arlight/envmap/EnvMap.h"
#include "arlight/envmap/Prefilter.h"
#include "arlight/post/Post.h"
#include "arlight/render/Renderer.h"
#include "arlight/sh/Band4.h"
#include "arlight/sh/Basis.h"

namespace arlight::render {

class RendererInspection {
  public:
    explicit RendererInspection(const Renderer& renderer) : mRenderer(renderer) {}
    /// The lat-long environment as uploaded (what the background shows).
    const envmap::EnvMap& environment() const;
    /// The residual environment the GPU projection and the prefiltered cube read (the environment itself
    /// when no lights were extracted).
    const envmap::EnvMap& residual() const;
    /// What the GPU projection adds to the residual's: the lights' cap mismatch (sh/Lights.h) and, under a
    /// ground, the probe's lower hemisphere replaced by the ground (GroundPlane::lightsObject).
    const sh::ShCoeffs& shOffset() const;
    /// The prefiltered cube as uploaded by setEnvironment (CPU-built; empty after updateEnvironment).
    const envmap::PrefilteredCube& prefiltered() const;
    /// The prefiltered cube the shading reads, read back from the GPU (arlight's face layout).
    envmap::PrefilteredCube readPrefiltered() const;
    /// The DFG table as uploaded.
    const Image<glm::vec2>& dfg() const;
    /// How many SH projections projectSh ran (it skips those that would change nothing).
    int shProjections() const;
    /// The SH radiance and irradiance coefficients the GPU computed last.
    void readShCoefficients(sh::ShCoeffs& radiance, sh::ShCoeffs& irradiance) const;
    /// The residual's band-4 irradiance coefficients the shading adds to readShCoefficients' (sh/Band4.h).
    sh::Band4 band4() const;
    /// The per-vertex accessibility the object is shaded with (mesh vertex order; all 1 when AO is off).
    std::vector<float> readAo() const;
    /// The per-vertex interreflection the object is shaded with (mesh vertex order, probe units; all 0 when
    /// off).
    std::vector<glm::vec3> readBounce() const;
    /// The per-vertex light the ground under the object changes (GroundPlane::lightsObject; mesh vertex
    /// order, probe units; all 0 without a ground or when off), added to the interreflection's.
    std::vector<glm::vec3> readGroundLight() const;
    /// The ground's diffuse albedo as its light onto the object takes it (a catcher's estimated from the
    /// probe); 0 without a ground.
    glm::vec3 groundAlbedo() const;
    /// Whether AO runs on the GPU with the current options (AoDevice::Auto resolved).
    bool aoOnGpu() const;
    /// The ground's per-vertex accessibility (kGroundGrid^2, row-major, or the proxy's; empty without one).
    std::vector<float> readGroundAo() const;
    /// How many of lights() cast shadows in the next frame (the first ones: they are brightest first).
    int shadowedLightCount() const;
    /// The size of the lights' visibility baked over a flat ground, catcher or drawn (a still scene's), 0 x 0
    /// while the ground looks the shadow maps up per pixel.
    glm::ivec2 bakedGroundTexels() const;
    /// Whether the last frame's object read its lights' visibility as an earlier frame of the same view kept
    /// it on screen (one sample a pixel, a still view and scene), not from the shadow maps.
    bool objectVisibilityRead() const;
    /// The exposure the post chain used last (read back).
    post::Exposure postExposure() const;
    /// The post chain's display-linear result (RGBA, row 0 at the top); throws Error without post.
    ImageRGBA readPostLinear() const;

  private:
    const Renderer& mRenderer;
};

}  // namespace arlight::render
