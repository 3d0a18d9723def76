#include "Environment.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "GlUpload.h"
#include "arlight/core/Error.h"
#include "arlight/gpu/Context.h"

namespace arlight::render {

// The lights leave the probe: SH projection and prefiltered cube read the residual.
void IblEnvironment::extract(const envmap::EnvMap& env, bool lightsWanted) {
    mPending = 1.0;
    mEnv = toLatLong(env);
    if (lightsWanted) {
        sh::LightExtraction extraction = sh::extractLights(mEnv, mSettings.lights);
        mAllLights = std::move(extraction.lights);
        mResidual = mAllLights.empty() ? mEnv : std::move(extraction.residual);
        mCapMismatch = extraction.capMismatch;
    } else {
        mAllLights.clear();
        mResidual = mEnv;
        mCapMismatch = {};
    }
    measureHemispheres();
    applyGround();
    uploadEnvironment(mEnv, mEnvTex);
    if (mAllLights.empty())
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
    mPending = 1.0;
}

void IblEnvironment::project(float dt) {
    if (!ready()) throw Error("Renderer: no environment set");
    if (!mEveryFrame && mProjected && mPending < 1e-6) return;
    // First projection, no elapsed time, or no smoothing: the new coefficients as they are.
    const bool smooth = mTimeConstant > 0.0f && dt >= 0.0f && mProjected;
    const float weight = smooth ? 1.0f - std::exp(-dt / mTimeConstant) : 1.0f;
    mProjection.project(residualTexture(), mResidual.width(), mResidual.height(),
                        mMethod == ShMethod::Uniform ? sh::GpuMethod::Uniform : sh::GpuMethod::Exact,
                        mUniformN, mOffset, mWindow, weight);
    mProjected = true;
    mPending *= 1.0 - static_cast<double>(weight);
    ++mProjections;
}

void IblEnvironment::measureHemispheres() {
    // Every texel, or every k-th in each direction for a probe wider than 1024 (bands 0 to 2 and cosine
    // integrals are smooth: a 1024-wide grid is well within 0.1% of them).
    const int step = std::max(1, mEnv.width() / 1024);
    glm::dvec3 above(0.0), below(0.0);
    std::array<glm::dvec3, 9> lower{}, unit{};
    for (int y = step / 2; y < mEnv.height(); y += step)
        for (int x = step / 2; x < mEnv.width(); x += step) {
            glm::vec3 d;
            if (!mEnv.texelDirection(x, y, d)) continue;
            const double w = mEnv.texelSolidAngle(x, y) * step * step;
            const glm::dvec3 l = glm::dvec3(mEnv.image().at(x, y)) * w;
            if (d.y >= 0.0f) {
                above += l * static_cast<double>(d.y);
                continue;
            }
            below -= l * static_cast<double>(d.y);
            const std::array<double, 9> b = sh::basisD(d.x, d.y, d.z);
            for (int i = 0; i < 9; ++i) lower[i] += b[i] * l, unit[i] += glm::dvec3(b[i] * w);
        }
    mAbove = glm::vec3(above), mBelow = glm::vec3(below);
    for (int i = 0; i < 9; ++i) mLowerProjection[i] = glm::vec3(lower[i]), mLowerUnit[i] = glm::vec3(unit[i]);
}

void IblEnvironment::applyGround() {
    mLights.clear();
    mOffset = mCapMismatch;
    for (const sh::Light& l : mAllLights) {
        if (!mGroundRadiance || l.direction.y >= 0.0f) {
            mLights.push_back(l);
            continue;
        }
        // A light below the horizon leaves: its cap is no longer taken from the SH either.
        const sh::ShCoeffs cap = sh::capProjection(l);
        for (int i = 0; i < 9; ++i) mOffset[i] += cap[i];
    }
    if (mGroundRadiance)
        for (int i = 0; i < 9; ++i) mOffset[i] += *mGroundRadiance * mLowerUnit[i] - mLowerProjection[i];
    mBand4 = sh::convolveCosine(sh::projectBand4(mResidual, mGroundRadiance));
}

bool IblEnvironment::setGroundRadiance(std::optional<glm::vec3> radiance) {
    if (radiance == mGroundRadiance) return false;
    mGroundRadiance = radiance;
    applyGround();
    mPending = 1.0;
    return true;
}

glm::mat3 IblEnvironment::toEnv() const {
    const float c = std::cos(-mSettings.rotation), s = std::sin(-mSettings.rotation);
    return glm::mat3(glm::vec3(c, 0.0f, -s), glm::vec3(0.0f, 1.0f, 0.0f), glm::vec3(s, 0.0f, c));
}

SkyLight IblEnvironment::skyLight() const {
    SkyLight light;
    sh::ShCoeffs radiance;
    mProjection.read(radiance, light.irradiance);
    light.lights = mLights;
    light.band4 = band4();
    light.toEnv = toEnv();
    light.above = mAbove, light.below = mBelow;
    return light;
}

}  // namespace arlight::render
