#pragma once
// ShadowMaps: one orthographic depth map per shadowed light (the brightest ShadowSettings::lights of the
// lights extracted from the probe), fitted to the object's bounding sphere; object and ground both cast.
// The shading reads them as percentage-closer soft shadows (shadow.glsl, docs/lights.md).

#include <vector>

#include "GroundReceiver.h"
#include "ObjectMesh.h"
#include "Programs.h"
#include "arlight/gpu/Gl.h"
#include "arlight/render/Renderer.h"
#include "arlight/sh/Lights.h"

namespace arlight::render {

/// One shadowed light's map placement: an orthographic view along the light, fitted to the casters'
/// bounding sphere (centre c, radius r) with a margin for the penumbra; depth from the plane r in front
/// of c to `range` behind it.
struct ShadowView {
    glm::mat4 viewProj{1.0f};  // world -> clip
    glm::mat4 toMap{1.0f};     // world -> (u, v, depth) in [0, 1]
    glm::mat3 rotation{1.0f};  // world -> light view axes
    float extent = 1.0f, range = 1.0f, tanHalfAngle = 0.0f, texel = 0.0f;
};

class ShadowMaps {
  public:
    explicit ShadowMaps(const gpu::ShaderLibrary& shaders);
    /// Sets the settings (validated; throws Error); the maps are redrawn.
    void setSettings(const ShadowSettings& settings);
    const ShadowSettings& settings() const { return mSettings; }
    /// The casters or the lights moved: the maps are redrawn at the next render.
    void invalidate() { mDirty = true; }
    /// How many lights cast shadows with these casters.
    int count(std::size_t lights, const ObjectMesh& object) const;
    /// Redraws the maps if invalidated (toEnv: world -> environment directions, the lights' frame;
    /// ownMaterials: the object's materials cut its shadow by their alpha, false under an override).
    void render(const ObjectMesh& object, const GroundReceiver& ground, const std::vector<sh::Light>& lights,
                const glm::mat3& toEnv, bool ownMaterials);
    /// Sets a shading program's shadow uniforms and binds the maps (no-op without shadowed lights).
    void bind(const MeshProgram& p) const;
    /// Unbinds the samplers bind() bound.
    static void unbind();

  private:
    void allocate(int size);
    ShadowDepthProgram mDepth;
    ShadowSettings mSettings;
    gpu::Texture mTexture;
    gpu::Sampler mDepthSampler, mCompareSampler;
    std::vector<gpu::Framebuffer> mFbos;
    int mSize = 0;
    std::vector<ShadowView> mViews;
    std::vector<glm::vec2> mBlockerDisc, mFilterDisc;  // the PCSS taps (Vogel discs), per settings
    bool mDirty = true;
};

}  // namespace arlight::render
