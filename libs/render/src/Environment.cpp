#include "Environment.h"

#include <cmath>

#include "GlUpload.h"
#include "arlight/core/Error.h"
#include "arlight/gpu/Context.h"

namespace arlight::render {

// The lights leave the probe: SH projection and prefiltered cube read the residual.
void IblEnvironment::extract(const envmap::EnvMap& env, bool lightsWanted) {
    mEnv = toLatLong(env);
    if (lightsWanted) {
        sh::LightExtraction extraction = sh::extractLights(mEnv, mSettings.lights);
        mLights = std::move(extraction.lights);
        mResidual = mLights.empty() ? mEnv : std::move(extraction.residual);
        mCapMismatch = extraction.capMismatch;
    } else {
        mLights.clear();
        mResidual = mEnv;
        mCapMismatch = {};
    }
    uploadEnvironment(mEnv, mEnvTex);
    if (mLights.empty())
        mResidualTex.reset();
    else
        uploadEnvironment(mResidual, mResidualTex);
}

void IblEnvironment::set(const envmap::EnvMap& env, const EnvironmentSettings& settings) {
    mSettings = settings;
    extract(env, true);
    mCube = envmap::prefilterGgx(mResidual, settings.specularSize, settings.specularLevels,
                                 settings.specularSamples);
    mPrefilter.upload(mCube);
    gpu::checkGlError("Renderer::setEnvironment");
}

void IblEnvironment::update(const envmap::EnvMap& env) {
    if (!ready())
        throw Error("Renderer: updateEnvironment needs a setEnvironment first (it sets the settings)");
    extract(env, mSettings.lights.maxLights > 0);
    mPrefilter.build(residualTexture(), mResidual.width(), mResidual.height(), mSettings.specularSize,
                     mSettings.specularLevels, mSettings.specularSamples);
    mCube.levels.clear();  // the CPU copy no longer describes the GPU cube
    gpu::checkGlError("Renderer::updateEnvironment");
}

void IblEnvironment::setProjection(ShMethod method, int uniformN, glm::vec3 window) {
    if (uniformN < 1) throw Error("SH uniform sampling needs N >= 1");
    mMethod = method, mUniformN = uniformN, mWindow = window;
}

void IblEnvironment::project(float dt) {
    if (!ready()) throw Error("Renderer: no environment set");
    // First projection, no elapsed time, or no smoothing: the new coefficients as they are.
    const bool smooth = mTimeConstant > 0.0f && dt >= 0.0f && mProjected;
    mProjection.project(residualTexture(), mResidual.width(), mResidual.height(),
                        mMethod == ShMethod::Uniform ? sh::GpuMethod::Uniform : sh::GpuMethod::Exact,
                        mUniformN, mCapMismatch, mWindow,
                        smooth ? 1.0f - std::exp(-dt / mTimeConstant) : 1.0f);
    mProjected = true;
}

glm::mat3 IblEnvironment::toEnv() const {
    const float c = std::cos(-mSettings.rotation), s = std::sin(-mSettings.rotation);
    return glm::mat3(glm::vec3(c, 0.0f, -s), glm::vec3(0.0f, 1.0f, 0.0f), glm::vec3(s, 0.0f, c));
}

}  // namespace arlight::render
