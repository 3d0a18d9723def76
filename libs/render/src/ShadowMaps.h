#pragma once
// ShadowMaps: one orthographic depth map per shadowed light (the brightest ShadowSettings::lights of the
// lights extracted from the probe), fitted to the object's bounding sphere; object and ground both cast.
// The shading reads them as percentage-closer soft shadows (shadow.glsl, docs/lights.md). A flat ground's
// lookups depend on the ground point alone: in a still scene they are baked once over the part of the
// ground the maps reach (bakeGround), and the ground reads them with one tap from any camera.

#include <cstdint>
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
    /// ownMaterials: the object's materials cut its shadow by their alpha, false under an override;
    /// frame: the renderer's frame count, for bakeGround).
    void render(const ObjectMesh& object, const GroundReceiver& ground, const std::vector<sh::Light>& lights,
                const glm::mat3& toEnv, bool ownMaterials, std::uint64_t frame);
    /// Bakes the lights' visibility over a flat ground (a catcher or drawn; not a proxy) from the maps, on
    /// the first frame after the one that drew them: the scene is still (a moving camera does not redraw
    /// them), and the ground then reads the baked texture (groundBaked) until the maps are redrawn; a
    /// scene that moves every frame never pays for a bake. (The object's own shadows keep the maps.) The
    /// rectangle is each map's square carried along its light onto the ground's plane, within the ground, in
    /// texels of twice the maps' finest (a penumbra is at least two map texels wide: the filter's least
    /// radius is one, and each tap is bilinear), at most kMaxGroundTexels a side. Outside it no map reaches,
    /// and the visibility is 1.
    void bakeGround(const GroundReceiver& ground, glm::vec3 objectCentre, std::uint64_t frame);
    static constexpr int kMaxGroundTexels = 1024;
    bool groundBaked() const { return mGroundBaked; }
    /// The baked texture's size (0 x 0 until baked).
    glm::ivec2 groundTexels() const { return mGroundBaked ? mGroundSize : glm::ivec2(0); }
    /// How many maps render() drew (0: no shadowed light), and how many times it drew them: the lookups of
    /// every point are what they were while version() is the same.
    int mapCount() const { return static_cast<int>(mViews.size()); }
    std::uint64_t version() const { return mVersion; }
    /// Sets a shading program's shadow uniforms and binds the maps (no-op without shadowed lights).
    void bind(const ShadowUniforms& p) const;
    /// Binds the baked visibility (groundBaked) and sets the ground program's mapping to it.
    void bindGround(const MeshProgram& p) const;
    /// Unbinds the samplers bind() and bindGround() bound.
    static void unbind();

  private:
    void allocate(int size);
    ShadowDepthProgram mDepth;
    GroundVisibilityProgram mGroundProgram;
    gpu::Texture mGroundTexture;
    gpu::Framebuffer mGroundFbo;
    gpu::Sampler mGroundSampler;
    gpu::VertexArray mEmptyVao = gpu::createVertexArray();
    glm::ivec2 mGroundSize{0};
    glm::vec4 mGroundUv{0.0f};  // world (x, z) -> uv: xz * xy + zw
    std::uint64_t mDrawnFrame = 0, mVersion = 0;
    bool mGroundBaked = false;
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
