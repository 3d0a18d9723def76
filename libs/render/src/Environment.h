#pragma once
// IblEnvironment: the image-based-lighting environment on the GPU - the lat-long probe the background
// shows, the lights extracted from it (sh/Lights.h) and the residual without them, the residual's
// GGX-prefiltered cube (envmap::GpuPrefilter: built on the CPU for a still probe, on the GPU for one that
// changes every frame) and its SH coefficients (sh::GpuProjection, smoothed over time).

#include <optional>
#include <vector>

#include "arlight/envmap/EnvMap.h"
#include "arlight/envmap/GpuPrefilter.h"
#include "arlight/gpu/Gl.h"
#include "arlight/render/Renderer.h"
#include "arlight/sh/GpuProjection.h"
#include "arlight/sh/Lights.h"

namespace arlight::render {

/// The diffuse light the environment gives a surface, on the CPU (the interreflection's and the ground's
/// light): the residual's irradiance coefficients (with the caps' mismatch), its lights, and world ->
/// probe axes.
struct SkyLight {
    sh::ShCoeffs irradiance{};
    sh::Band4 band4{};  ///< the residual's band-4 irradiance (IblEnvironment::band4)
    /// The residual's diffuse irradiance at a normal (environment axes): the nine coefficients and band 4.
    glm::vec3 ambient(const glm::vec3& nEnv) const { return sh::Irradiance(irradiance, band4).at(nEnv); }
    std::vector<sh::Light> lights;
    glm::mat3 toEnv{1.0f};
    /// The probe's own irradiance on an upward and a downward normal (IblEnvironment::above, below).
    glm::vec3 above{0.0f}, below{0.0f};
};

class IblEnvironment {
  public:
    /// setEnvironment: the probe, its lights and residual, the CPU-prefiltered cube uploaded.
    void set(const envmap::EnvMap& env, const EnvironmentSettings& settings);
    /// updateEnvironment: a new frame of the probe with the same settings, prefiltered on the GPU.
    void update(const envmap::EnvMap& env);
    /// Whether an environment was set.
    bool ready() const { return mEnvTex.id() != 0; }

    void setRotation(float radians) { mSettings.rotation = radians; }
    void setIntensity(float intensity) { mSettings.intensity = intensity; }
    void setProjection(ShMethod method, int uniformN, glm::vec3 window);
    void setSmoothing(float timeConstant) { mTimeConstant = timeConstant; }
    /// Whether project() runs even when it would give the coefficients it gave last (the paper's Figure 9
    /// measures the projection every frame).
    void setProjectEveryFrame(bool on) { mEveryFrame = on; }
    /// The SH projection of the residual (dt: seconds since the last one, for the smoothing; < 0: none).
    /// Skipped, unless setProjectEveryFrame, once the coefficients hold the projection of the current
    /// residual, settings and offset: after a change, the first projection without smoothing, or the
    /// smoothed ones until what is left of the change is below 1e-6 of it (float precision).
    void project(float dt);
    /// How many projections ran (the skipped ones not counted).
    int projections() const { return mProjections; }

    /// The last projection's light (its coefficients read back from the GPU), the lights and the axes.
    SkyLight skyLight() const;
    /// World direction -> environment direction: rotateY(d, -rotation).
    glm::mat3 toEnv() const;
    const EnvironmentSettings& settings() const { return mSettings; }
    const envmap::EnvMap& env() const { return mEnv; }
    const envmap::EnvMap& residual() const { return mResidual; }
    /// The lights the surfaces take: the probe's, but those below the horizon under a ground.
    const std::vector<sh::Light>& lights() const { return mLights; }
    /// Added to the residual's projection: the caps' mismatch (Lights.h, step 6; zero without lights), and
    /// under a ground the probe's lower hemisphere replaced by the ground's radiance.
    const sh::ShCoeffs& shOffset() const { return mOffset; }
    /// The residual's band-4 irradiance coefficients (sh/Band4.h: what the nine leave out), projected on
    /// the CPU with each new probe; under a ground, with the lower hemisphere the ground's. Zero under a
    /// deringing window (setProjection's window other than 1: the ringing it removes is band 4's too).
    sh::Band4 band4() const { return mWindow == glm::vec3(1.0f) ? mBand4 : sh::Band4{}; }
    /// The irradiance the whole probe (lights and all) gives an upward normal and a downward one: cosine
    /// integrals over its texels.
    glm::vec3 above() const { return mAbove; }
    glm::vec3 below() const { return mBelow; }
    /// An object standing on a ground sees the ground below its horizon, not the probe's lower hemisphere
    /// (taken from the probe's height, it holds walls, windows and lamps below that height): under a ground
    /// of uniform `radiance` the residual's SH takes it instead of the probe's lower hemisphere, and the
    /// lights below the horizon are dropped (their light is in the ground's). Nullopt: the probe as it is.
    /// Returns whether anything changed.
    bool setGroundRadiance(std::optional<glm::vec3> radiance);
    /// The CPU-built cube (empty after update()).
    const envmap::PrefilteredCube& cpuCube() const { return mCube; }

    GLuint envTexture() const { return mEnvTex.id(); }
    /// The residual's texture (the probe's when no light was extracted).
    GLuint residualTexture() const { return mResidualTex.id() ? mResidualTex.id() : mEnvTex.id(); }
    const envmap::GpuPrefilter& prefilter() const { return mPrefilter; }
    const sh::GpuProjection& projection() const { return mProjection; }

  private:
    void extract(const envmap::EnvMap& env, bool lightsWanted);
    void measureHemispheres();
    void applyGround();
    EnvironmentSettings mSettings;
    envmap::EnvMap mEnv, mResidual;
    std::vector<sh::Light> mAllLights, mLights;
    sh::ShCoeffs mCapMismatch{}, mOffset{};
    glm::vec3 mAbove{0.0f}, mBelow{0.0f};
    // The radiance SH projection of the probe's lower hemisphere, and of a unit radiance over it.
    sh::ShCoeffs mLowerProjection{}, mLowerUnit{};
    sh::Band4 mBand4{};
    std::optional<glm::vec3> mGroundRadiance;
    envmap::PrefilteredCube mCube;
    gpu::Texture mEnvTex, mResidualTex;
    envmap::GpuPrefilter mPrefilter;
    sh::GpuProjection mProjection;
    ShMethod mMethod = ShMethod::Exact;
    int mUniformN = 32;
    glm::vec3 mWindow{1.0f};
    float mTimeConstant = 0.0f;  // seconds; 0: no temporal smoothing
    bool mProjected = false;     // the coefficient buffer holds a projection to blend with
    // The share of the last change of the projection's inputs that the coefficients have not yet taken (1
    // after a change; each projection multiplies it by 1 - its blend weight).
    double mPending = 1.0;
    bool mEveryFrame = false;
    int mProjections = 0;
};

}  // namespace arlight::render
