#include "GroundReceiver.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "GlUpload.h"
#include "arlight/ao/Interreflection.h"
#include "arlight/ao/RayTraced.h"
#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/core/Parallel.h"
#include "arlight/gpu/Context.h"
#include "arlight/io/Shapes.h"

namespace arlight::render {

void GroundReceiver::set(std::optional<GroundPlane> ground) {
    if (ground && !ground->proxy &&
        !(ground->size > 0.0f && std::isfinite(ground->size) && std::isfinite(ground->height)))
        throw Error("the ground needs a finite size > 0 and a finite height");
    if (ground && ground->proxy &&
        (ground->proxy->indices.empty() || ground->proxy->normals.size() != ground->proxy->positions.size()))
        throw Error("the ground's proxy mesh needs triangles and a normal per vertex");
    mGround = std::move(ground);
    if (!mGround) return;
    const io::Mesh plane = mGround->proxy ? *mGround->proxy : io::planeGrid(mGround->size, kGroundGrid);
    mLocal = plane.positions;
    mNormals.clear();
    for (const glm::vec3& n : plane.normals)
        mNormals.push_back(glm::length(n) > 0.0f ? glm::normalize(n) : glm::vec3(0.0f, 1.0f, 0.0f));
    mArea.assign(plane.positions.size(), 0.0f);
    for (std::size_t t = 0; t + 2 < plane.indices.size(); t += 3) {
        const glm::vec3 &a = mLocal[plane.indices[t]], &b = mLocal[plane.indices[t + 1]],
                        &c = mLocal[plane.indices[t + 2]];
        const float third = glm::length(glm::cross(b - a, c - a)) / 6.0f;
        for (int k = 0; k < 3; ++k) mArea[plane.indices[t + static_cast<std::size_t>(k)]] += third;
    }
    double areaSum = 0.0;
    for (float a : mArea) areaSum += a;
    mSpacing =
        static_cast<float>(std::sqrt(areaSum / static_cast<double>(std::max<std::size_t>(1, mArea.size()))));
    mAo.assign(plane.positions.size(), 1.0f);
    mUniformAo = mAo;
    mLightHidden.assign(plane.positions.size(), glm::vec4(0.0f));
    mLightsDirty = true;
    mSeen.assign(static_cast<std::size_t>(SkyRegions::kCount) * mAo.size(), 0.0f);
    mBlocked = mSeen;
    mAoDirty = true;
    mBounce.clear();
    mBounceDirty = true;
    const std::vector<float> interleaved =
        interleaveVertices(plane.positions, plane.normals, StaticAttributes::of(plane));
    mVertices = gpu::createBuffer(interleaved.size() * sizeof(float), interleaved.data());
    mIndices = gpu::createBuffer(plane.indices.size() * sizeof(std::uint32_t), plane.indices.data());
    mIndexCount = static_cast<GLsizei>(plane.indices.size());
    mVao = meshVertexArray(mVertices.id(), mIndices.id());
    // Attribute 3: the ground's accessibility (computeAo).
    mAoBuffer = gpu::createBuffer(mAo.size() * sizeof(float), mAo.data(), GL_DYNAMIC_STORAGE_BIT);
    glVertexArrayVertexBuffer(mVao.id(), 1, mAoBuffer.id(), 0, sizeof(float));
    glEnableVertexArrayAttrib(mVao.id(), 3);
    // Attribute 9: what the object hides of the traced lights (traceLights).
    mLightBuffer = gpu::createBuffer(mLightHidden.size() * sizeof(glm::vec4), mLightHidden.data(),
                                     GL_DYNAMIC_STORAGE_BIT);
    glVertexArrayVertexBuffer(mVao.id(), 4, mLightBuffer.id(), 0, sizeof(glm::vec4));
    glEnableVertexArrayAttrib(mVao.id(), 9);
    gpu::checkGlError("Renderer::setGround");
}

bool GroundReceiver::tracesLight(double halfAngle, float objectRadius) const {
    return mGround && 2.0 * objectRadius * std::tan(std::min(halfAngle, 1.5)) >= 2.0 * mSpacing;
}

void GroundReceiver::setTracedLights(std::vector<std::vector<glm::vec3>> directions) {
    if (directions.size() > static_cast<std::size_t>(kMaxShadowedLights))
        directions.resize(static_cast<std::size_t>(kMaxShadowedLights));
    if (directions == mTraced) return;
    mTraced = std::move(directions);
    mLightsDirty = true;
}

glm::vec4 GroundReceiver::tracedLights() const {
    glm::vec4 mask(0.0f);
    for (std::size_t i = 0; i < mTraced.size(); ++i)
        mask[static_cast<int>(i)] = mTraced[i].empty() ? 0.0f : 1.0f;
    return mask;
}

void GroundReceiver::traceLights(const ao::Surfels* surfels, glm::vec3 centre, float radius) {
    mLightsDirty = false;
    mLightHidden.assign(mLocal.size(), glm::vec4(0.0f));
    std::vector<glm::vec3> points, normals;
    const std::vector<std::size_t> which = surfels && !surfels->empty()
                                               ? nearVertices(centre, radius, points, normals)
                                               : std::vector<std::size_t>{};
    for (std::size_t k = 0; k < which.size(); ++k) points[k] += 1e-5f * normals[k];  // (where the AO's leave)
    const glm::vec4 bound(centre, radius);
    for (std::size_t l = 0; l < mTraced.size(); ++l) {
        if (mTraced[l].empty() || which.empty()) continue;
        // Each vertex's rays along the light's shape. The directions are equal shares of the light's power,
        // so the irradiance the object hides is the power times the mean over them of the cosine at the
        // vertex where a ray is blocked: the region's own, not its cap's. Only the rays that pass within the
        // object's bounding sphere are cast; the rest are seen.
        const std::vector<float> hidden =
            ao::rayTracedHiddenShare(*surfels, points, normals, mTraced[l], &bound);
        for (std::size_t k = 0; k < which.size(); ++k)
            mLightHidden[which[k]][static_cast<int>(l)] = hidden[k];
    }
    glNamedBufferSubData(mLightBuffer.id(), 0,
                         static_cast<GLsizeiptr>(mLightHidden.size() * sizeof(glm::vec4)),
                         mLightHidden.data());
}

glm::mat4 GroundReceiver::model(glm::vec3 objectCentre) const {
    if (mGround && mGround->proxy) return glm::mat4(1.0f);
    return glm::translate(glm::mat4(1.0f),
                          glm::vec3(objectCentre.x, mGround ? mGround->height : 0.0f, objectCentre.z));
}

float GroundReceiver::castingRadius(glm::vec3 centre, float objectRadius) const {
    float r = objectRadius;
    if (!mGround) return r;
    if (mGround->proxy) {
        for (const glm::vec3& q : mLocal) r = std::max(r, glm::length(q - centre));
        return r;
    }
    return std::max(r, std::hypot(centre.y - mGround->height, mGround->size * 0.70710678f));
}

std::vector<std::size_t> GroundReceiver::nearVertices(glm::vec3 centre, float radius,
                                                      std::vector<glm::vec3>& points,
                                                      std::vector<glm::vec3>& normals) const {
    const glm::mat4 toWorld = model(centre);
    std::vector<std::size_t> which;
    for (std::size_t i = 0; i < mLocal.size(); ++i) {
        const glm::vec3 p = glm::vec3(toWorld * glm::vec4(mLocal[i], 1.0f));
        if (glm::length(p - centre) > kReach * radius) continue;
        points.push_back(p);
        normals.push_back(mNormals[i]);
        which.push_back(i);
    }
    return which;
}

void GroundReceiver::computeAo(const ao::Surfels* surfels, glm::vec3 centre, float radius) {
    if (!mGround) return;
    if (mAoDirty || mLightsDirty) traceLights(surfels, centre, radius);
    if (!mAoDirty) return;
    mAoDirty = false;
    mBounceDirty = true;  // (its blocked part of the sky)
    constexpr auto kBins = static_cast<std::size_t>(SkyRegions::kCount);
    mUniformAo.assign(mLocal.size(), 1.0f);
    mSeen.assign(kBins * mLocal.size(), 0.0f);
    mBlocked = mSeen;
    mHits = {};
    mHitVertices.clear();
    if (surfels && !surfels->empty()) {
        // Rays from the grid vertices against the object (cosine-weighted, 256 each: a ray is 0.4%), for
        // the vertices near the object's centre; beyond 10 bounding radii a sphere of that radius hides at
        // most (1/10)^3 = 0.1% of the sky, and the vertices beyond the reach keep 1. The rays are counted per
        // sky region for the sky's weights (weigh), which can weigh a region 8 times the sky's mean: so
        // within 30 radii (8 (1/30)^3 = 0.03%), weighed or not (the weights can be turned on without new
        // rays).
        std::vector<glm::vec3> points, normals;
        const std::vector<std::size_t> which = nearVertices(centre, radius, points, normals);
        ao::RayTraceSettings st;
        st.rays = 256;
        SkyRegions::countIn(st);
        st.recordHits = true;  // (the object's light onto the ground comes back along them: computeBounce)
        ao::RayTraceResult near = ao::rayTracedAccessibilityAt(*surfels, points, normals, st);
        for (std::size_t k = 0; k < which.size(); ++k) {
            mUniformAo[which[k]] = near.accessibility[k];
            std::copy_n(&near.binned[kBins * k], kBins, &mSeen[kBins * which[k]]);
            std::copy_n(&near.binnedBlocked[kBins * k], kBins, &mBlocked[kBins * which[k]]);
        }
        mHits.rays = std::move(near.rays);
        mHits.hits = std::move(near.hits);
        mHits.hitStart = std::move(near.hitStart);
        mHitVertices = which;
    }
    weigh();
}

void GroundReceiver::computeBounce(const ao::Surfels* surfels, std::span<const glm::vec3> radiosity) {
    if (!mGround || !mBounceDirty) return;
    mBounceDirty = false;
    mBounce.assign(mLocal.size(), glm::vec3(0.0f));
    if (!surfels || surfels->empty() || radiosity.size() != surfels->size() || mHits.hitStart.empty()) {
        glDisableVertexArrayAttrib(mVao.id(), 7);
        return;
    }
    // Along the rays computeAo cast (the vertices within 30 bounding radii: beyond, the object's light is
    // below (1/30)^2 of its radiosity), the radiosity where they met the object's front faces.
    const std::vector<glm::vec3> near = ao::bounceFromHits(*surfels, mHits, radiosity);
    for (std::size_t k = 0; k < mHitVertices.size(); ++k) mBounce[mHitVertices[k]] = near[k];
    mBounceBuffer = gpu::createBuffer(mBounce.size() * sizeof(glm::vec3), mBounce.data());
    glVertexArrayVertexBuffer(mVao.id(), 2, mBounceBuffer.id(), 0, sizeof(glm::vec3));
    glEnableVertexArrayAttrib(mVao.id(), 7);
    gpu::checkGlError("Renderer::groundBounce");
}

glm::vec3 GroundReceiver::albedo(glm::vec3 above, glm::vec3 below) const {
    if (!mGround) return glm::vec3(0.0f);
    if (!mGround->catcher) return mGround->material.baseColor * (1.0f - mGround->material.metallic);
    return glm::clamp(below / glm::max(above, glm::vec3(1e-20f)), glm::vec3(0.0f), glm::vec3(1.0f));
}

namespace {

// `count` directions over a cap (equal solid angles: a Fibonacci spiral in cos theta and phi about its axis).
std::vector<glm::vec3> capDirections(glm::vec3 axis, float cosHalfAngle, int count) {
    const glm::vec3 helper =
        std::abs(axis.y) < 0.9f ? glm::vec3(0.0f, 1.0f, 0.0f) : glm::vec3(1.0f, 0.0f, 0.0f);
    const glm::vec3 t = glm::normalize(glm::cross(helper, axis)), b = glm::cross(axis, t);
    std::vector<glm::vec3> dirs;
    for (int k = 0; k < count; ++k) {
        const float c =
            1.0f - (static_cast<float>(k) + 0.5f) / static_cast<float>(count) * (1.0f - cosHalfAngle);
        const float sn = std::sqrt(std::max(0.0f, 1.0f - c * c)), phi = 2.39996323f * static_cast<float>(k);
        dirs.push_back(c * axis + sn * (std::cos(phi) * t + std::sin(phi) * b));
    }
    return dirs;
}

// The share of a light's cap a ground point sees past the object: 16 rays over the cap against the
// surfels' discs.
float capVisibility(const ao::Surfels& surfels, const ao::SurfelTree& tree, glm::vec3 origin, glm::vec3 axis,
                    float cosHalfAngle) {
    constexpr int kRays = 16;
    int seen = 0;
    for (const glm::vec3& d : capDirections(axis, cosHalfAngle, kRays))
        seen += ao::discVisibilityFrom(surfels, tree, origin, d) > 0.0f ? 1 : 0;
    return static_cast<float>(seen) / kRays;
}

}  // namespace

std::vector<glm::vec3> GroundReceiver::lightDirections(const sh::Light& light, const glm::mat3& toWorld) {
    std::vector<glm::vec3> dirs =
        light.shape.empty() ? capDirections(light.direction, static_cast<float>(std::cos(light.halfAngle())),
                                            sh::kShapeSamples)
                            : light.shape;
    for (glm::vec3& d : dirs) d = glm::normalize(toWorld * d);
    return dirs;
}

std::vector<glm::vec3> GroundReceiver::lightOnObject(const ao::Surfels& surfels, const ao::SurfelTree& tree,
                                                     std::span<const float> accessibility,
                                                     const SkyLight& sky, glm::vec3 centre,
                                                     float radius) const {
    if (!mGround || !mGround->lightsObject || surfels.empty()) return std::vector<glm::vec3>(surfels.size());
    const glm::vec3 rho = albedo(sky.above, sky.below);
    const glm::mat3 toWorld = glm::transpose(sky.toEnv);
    std::vector<glm::vec3> points, normals;
    const std::vector<std::size_t> which = nearVertices(centre, radius, points, normals);
    // Each near vertex's change of radiosity; the ones that change by less than 0.1% of their own are left.
    std::vector<glm::vec3> change(which.size(), glm::vec3(0.0f));
    std::vector<unsigned char> keep(which.size(), 0);
    parallelFor(
        static_cast<std::int64_t>(which.size()),
        [&](std::int64_t kk) {
            const auto k = static_cast<std::size_t>(kk);
            const std::size_t v = which[k];
            const glm::vec3 nEnv = sky.toEnv * normals[k];
            const glm::vec3 ambient = sky.ambient(nEnv);
            glm::vec3 full = ambient, taken = ambient * (1.0f - mAo[v]);
            const glm::vec3 origin = points[k] + 1e-4f * radius * normals[k];
            for (std::size_t i = 0; i < sky.lights.size(); ++i) {
                const sh::Light& l = sky.lights[i];
                const glm::vec3 cap = sh::capIrradiance(l, nEnv);
                if (!(luminance(cap) > 0.0f)) continue;
                full += cap;
                if (i < mTraced.size() && !mTraced[i].empty()) {  // (its shape's rays: traceLights)
                    taken += glm::vec3(l.power) * mLightHidden[v][static_cast<int>(i)];
                    continue;
                }
                if (tree.nodes().empty()) continue;
                const auto cosHalf = static_cast<float>(std::cos(l.halfAngle()));
                taken += cap * (1.0f - capVisibility(surfels, tree, origin, toWorld * l.direction, cosHalf));
            }
            const glm::vec3 bounce = mBounce.empty() ? glm::vec3(0.0f) : mBounce[v];
            change[k] = rho * (bounce - taken);
            keep[k] = std::abs(luminance(change[k])) > 1e-3f * luminance(rho * full);
        },
        16);
    ao::DiscEmitters e;
    for (std::size_t k = 0; k < which.size(); ++k) {
        if (!keep[k]) continue;
        e.positions.push_back(points[k]);
        e.normals.push_back(normals[k]);
        e.areas.push_back(mArea[which[k]]);
        e.radiosity.push_back(change[k]);
    }
    return ao::irradianceFromDiscs(surfels, accessibility, e);
}

void GroundReceiver::setSky(const envmap::EnvMap* residual, const glm::mat3& toEnv) {
    mSky.set(residual, toEnv);
    if (mGround && !mAoDirty) weigh();
}

void GroundReceiver::weigh() {
    // Per vertex: the sky's light it would see, and what the object hides of it, region by region.
    constexpr auto kBins = static_cast<std::size_t>(SkyRegions::kCount);
    mAo.resize(mUniformAo.size());
    for (std::size_t i = 0; i < mAo.size(); ++i)
        mAo[i] = mSky.accessibility(std::span(mSeen).subspan(kBins * i, kBins),
                                    std::span(mBlocked).subspan(kBins * i, kBins), mUniformAo[i]);
    glNamedBufferSubData(mAoBuffer.id(), 0, static_cast<GLsizeiptr>(mAo.size() * sizeof(float)), mAo.data());
}

void GroundReceiver::draw() const {
    glBindVertexArray(mVao.id());
    glDrawElements(GL_TRIANGLES, mIndexCount, GL_UNSIGNED_INT, nullptr);
}

}  // namespace arlight::render
