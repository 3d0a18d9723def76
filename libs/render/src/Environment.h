#pragma once
// IblEnvironment: the image-based-lighting environment on the GPU - the lat-long probe the background
// shows, the lights extracted from it (sh/Lights.h) and the residual without them, the residual's
// GGX-prefiltered cube (envmap::GpuPrefilter: built on the CPU for a still probe, on the GPU for one that
// changes every frame) and its SH coefficients (sh::GpuProjection, smoothed over time).

#include <vector>

#include "arlight/envmap/EnvMap.h"
#include "arlight/envmap/GpuPrefilter.h"
#include "arlight/gpu/Gl.h"
#include "arlight/render/Renderer.h"
#include "arlight/sh/GpuProjection.h"
#include "arlight/sh/Lights.h"

namespace arlight::render {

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
    /// The SH projection of the residual (dt: seconds since the last one, for the smoothing; < 0: none).
    void project(float dt);

    /// World direction -> environment direction: rotateY(d, -rotation).
    glm::mat3 toEnv() const;
    const EnvironmentSettings& settings() const { return mSettings; }
    const envmap::EnvMap& env() const { return mEnv; }
    const envmap::EnvMap& residual() const { return mResidual; }
    const std::vector<sh::Light>& lights() const { return mLights; }
    /// Added to the residual's projection (Lights.h, step 6; zero without lights).
    const sh::ShCoeffs& capMismatch() const { return mCapMismatch; }
    /// The CPU-built cube (empty after update()).
    const envmap::PrefilteredCube& cpuCube() const { return mCube; }

    GLuint envTexture() const { return mEnvTex.id(); }
    /// The residual's texture (the probe's when no light was extracted).
    GLuint residualTexture() const { return mResidualTex.id() ? mResidualTex.id() : mEnvTex.id(); }
    const envmap::GpuPrefilter& prefilter() const { return mPrefilter; }
    const sh::GpuProjection& projection() const { return mProjection; }

  private:
    void extract(const envmap::EnvMap& env, bool lightsWanted);
    EnvironmentSettings mSettings;
    envmap::EnvMap mEnv, mResidual;
    std::vector<sh::Light> mLights;
    sh::ShCoeffs mCapMismatch{};
    envmap::PrefilteredCube mCube;
    gpu::Texture mEnvTex, mResidualTex;
    envmap::GpuPrefilter mPrefilter;
    sh::GpuProjection mProjection;
    ShMethod mMethod = ShMethod::Exact;
    int mUniformN = 32;
    glm::vec3 mWindow{1.0f};
    float mTimeConstant = 0.0f;  // seconds; 0: no temporal smoothing
    bool mProjected = false;     // the coefficient buffer holds a projection to blend with
};

}  // namespace arlight::render
