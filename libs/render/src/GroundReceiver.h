#pragma once
// GroundReceiver: the ground under the object (render::GroundPlane) on the GPU - a grid (or a proxy mesh
// of the real surroundings) that is drawn shaded or, as a shadow catcher, multiplies what is behind it -
// and its per-vertex accessibility, ray traced against the object's surfels (ao::rayTracedAccessibilityAt):
// with the sky's light (the residual environment), the share of the vertex's irradiance from it that the
// object leaves: the rays are counted per region of directions (SkyRegions), seen and blocked, and weighed by
// the sky's mean light in each region, so that a new sky or rotation costs no rays; without a sky, the
// uniform (cosine-weighted) accessibility. A shadowed light too wide for its shadow maps to be needed (its
// penumbra spans several vertices: tracesLight) is ray traced at the vertices too, along its shape (the
// probe's own texels: sh::Light::shape), and the ground takes what the object hides of it from those rays
// instead of its maps.

#include <optional>
#include <span>
#include <vector>

#include "Environment.h"
#include "SkyRegions.h"
#include "arlight/ao/Interreflection.h"
#include "arlight/ao/RayTraced.h"
#include "arlight/ao/SurfelTree.h"
#include "arlight/ao/Surfels.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/gpu/Gl.h"
#include "arlight/render/Renderer.h"
#include "arlight/sh/Basis.h"
#include "arlight/sh/Lights.h"

namespace arlight::render {

class GroundReceiver {
  public:
    /// Sets the ground or none; throws Error on a bad plane or proxy.
    void set(std::optional<GroundPlane> ground);
    bool present() const { return mGround.has_value(); }
    /// Sets GroundPlane::environmentShadow (the caller weighs the rays again with setSky).
    void setEnvironmentShadow(bool on) {
        if (mGround) mGround->environmentShadow = on;
    }
    /// Sets GroundPlane::lightsObject (the light onto the object is redone at the next computeBounce).
    void setLightsObject(bool on) {
        if (mGround) mGround->lightsObject = on, mBounceDirty = true;
    }
    const GroundPlane& plane() const { return *mGround; }
    /// Ground -> world: under the object's centre at the plane's height (a proxy is in world coordinates).
    glm::mat4 model(glm::vec3 objectCentre) const;
    /// The radius about `centre` that holds the ground's casting part (for the shadow maps' depth range).
    float castingRadius(glm::vec3 centre, float objectRadius) const;
    /// The object moved or its AO changed: the ground's AO is redone at the next computeAo.
    void invalidateAo() { mAoDirty = true; }
    /// Recomputes the accessibility if invalidated (1 everywhere without `surfels`).
    void computeAo(const ao::Surfels* surfels, glm::vec3 centre, float radius);
    /// The light the occlusion is weighed by: the residual environment (`toEnv`: world direction ->
    /// its direction), or none (nullptr: uniform). Weighs the last rays again (no rays are cast).
    void setSky(const envmap::EnvMap* residual, const glm::mat3& toEnv);
    /// The object's radiosity changed: the light it reflects onto the ground is redone at the next
    /// computeBounce.
    void invalidateBounce() { mBounceDirty = true; }
    bool bounceDirty() const { return mGround && mBounceDirty; }
    /// The light the object reflects onto the ground, from the object's per-surfel radiosity gathered along
    /// the rays computeAo cast (ao::bounceFromHits: the radiosity where each ray met a front face), into the
    /// vertex array (attribute 7), if invalidated; none (0) without `surfels` (those computeAo traced).
    /// A drawn ground adds it to its irradiance, and a catcher's ratio to the light it keeps: near a bright
    /// object the ratio is above 1, as a path tracer's is. A new radiosity casts no rays.
    void computeBounce(const ao::Surfels* surfels, std::span<const glm::vec3> radiosity);
    /// The ground's diffuse albedo: a drawn ground's material; a catcher's, the real ground's as the probe
    /// shows it: the irradiance the probe gives a downward normal over an upward one's (`below`, `above`:
    /// the ground under the probe, lit by the sky above it), per channel, clamped to [0, 1].
    glm::vec3 albedo(glm::vec3 above, glm::vec3 below) const;
    /// What the object changes in the ground's light onto the object (GroundPlane::lightsObject), per
    /// surfel of `surfels`: the probe's ground already lights the object from below, as the ground is
    /// without it; here the ground reflects, albedo times, what the object takes from its irradiance
    /// (the sky it hides, 1 - the vertex's accessibility, and each light's cap where 16 rays within the cap
    /// meet the surfels, or a traced light's hidden share: lightHidden) less what the object's light adds
    /// (computeBounce's), each ground vertex a disc of its area (ao::irradianceFromDiscs; `accessibility` is
    /// the surfels'). Negative under the object. Zero without a ground or with lightsObject off. Call after
    /// computeAo and computeBounce.
    std::vector<glm::vec3> lightOnObject(const ao::Surfels& surfels, const ao::SurfelTree& tree,
                                         std::span<const float> accessibility, const SkyLight& sky,
                                         glm::vec3 centre, float radius) const;
    /// Whether the ground ray traces a light of this half-angle (radians) under an object of this bounding
    /// radius instead of taking its shadow maps' PCSS: when the penumbra one radius behind the object,
    /// 2 r tan s, spans at least two of the ground's vertex spacings, so that the vertices resolve it. Those
    /// penumbrae are wide; PCSS takes one mean blocker depth for its whole filter, which for a low, wide
    /// source (a window) under a tall object spreads the shadow and moves it away from the object.
    bool tracesLight(double halfAngle, float objectRadius) const;
    /// The shadowed lights the ground ray traces (index: the shadow map's; at most kMaxShadowedLights),
    /// each its shape's directions (world axes; empty: that light keeps its maps). A change is ray traced
    /// at the next computeAo.
    void setTracedLights(std::vector<std::vector<glm::vec3>> directions);
    /// A light's directions for setTracedLights: its shape, or its cap's (64 over equal solid angles) for a
    /// light without one; `toWorld`: probe -> world axes.
    static std::vector<glm::vec3> lightDirections(const sh::Light& light, const glm::mat3& toWorld);
    /// Per shadowed light, 1 where the ground takes its vertices' ray-traced visibility, else 0.
    glm::vec4 tracedLights() const;
    /// Per vertex (grid or proxy order), per traced light, the irradiance the object hides of it over the
    /// light's power (the mean over its directions of the cosine where a ray is blocked; 0 for the others).
    const std::vector<glm::vec4>& lightHidden() const { return mLightHidden; }
    /// The per-vertex light from the object (grid or proxy order; empty until computed, or none).
    const std::vector<glm::vec3>& bounce() const { return mBounce; }
    /// The per-vertex accessibility (grid or proxy order).
    const std::vector<float>& ao() const { return mAo; }
    /// Draws the ground's triangles with the bound program.
    void draw() const;

  private:
    // The vertices within kReach bounding radii of the object (world points, normals; their indices): the
    // ones its rays and its light reach.
    static constexpr float kReach = 30.0f;
    std::vector<std::size_t> nearVertices(glm::vec3 centre, float radius, std::vector<glm::vec3>& points,
                                          std::vector<glm::vec3>& normals) const;
    std::optional<GroundPlane> mGround;
    gpu::VertexArray mVao;
    gpu::Buffer mVertices, mIndices, mAoBuffer, mBounceBuffer, mLightBuffer;
    GLsizei mIndexCount = 0;
    void weigh();
    std::vector<glm::vec3> mLocal, mNormals;  // grid (or proxy) vertices and normals, ground space
    std::vector<float> mArea;                 // per vertex, a third of its triangles' area
    std::vector<float> mAo;
    std::vector<float> mUniformAo;       // the rays' uniform accessibility
    std::vector<float> mSeen, mBlocked;  // per vertex and sky region, the share of its rays, and blocked
    SkyRegions mSky;                     // the sky's light per region (or uniform)
    bool mAoDirty = true;
    std::vector<std::vector<glm::vec3>> mTraced;  // per shadowed light, its directions (world; empty: maps)
    std::vector<glm::vec4> mLightHidden;          // per vertex, what the object hides of each (lightHidden)
    float mSpacing = 0.0f;                        // the vertices' spacing (the root of their mean area)
    bool mLightsDirty = true;
    void traceLights(const ao::Surfels* surfels, glm::vec3 centre, float radius);
    ao::RayTraceResult mHits;               // computeAo's rays: their count and front-face hits
    std::vector<std::size_t> mHitVertices;  // the vertex of each of its receivers
    std::vector<glm::vec3> mBounce;         // the object's light, per vertex
    bool mBounceDirty = true;
};

}  // namespace arlight::render
