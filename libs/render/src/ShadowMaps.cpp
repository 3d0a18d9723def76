#include "ShadowMaps.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>
#include <optional>

#include "ShaderInterface.h"
#include "arlight/core/Error.h"
#include "arlight/gpu/Context.h"

namespace arlight::render {

namespace {

ShadowView fitShadowView(const glm::vec3& towardLight, double halfAngle, const glm::vec3& centre,
                         float radius, float sceneRadius, int mapSize) {
    ShadowView s;
    const glm::vec3 up =
        std::abs(towardLight.y) > 0.99f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    const glm::mat4 view = glm::lookAt(centre + towardLight * radius, centre, up);
    s.tanHalfAngle = static_cast<float>(std::tan(std::min(halfAngle, 1.2)));
    // Penumbrae reach at most the receivers' distance times tan(s) past the casters' footprint.
    const float half = radius + std::min(2.0f * radius * s.tanHalfAngle, radius);
    s.range = radius + sceneRadius + radius;
    const glm::mat4 proj = glm::ortho(-half, half, -half, half, 0.0f, s.range);
    s.viewProj = proj * view;
    const glm::mat4 bias =
        glm::translate(glm::mat4(1.0f), glm::vec3(0.5f)) * glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
    s.toMap = bias * s.viewProj;
    s.rotation = glm::mat3(view);
    s.extent = 2.0f * half;
    s.texel = s.extent / static_cast<float>(mapSize);
    return s;
}

// The Vogel disc of n taps (unit radius): tap k at sqrt((k + 0.5) / n), k times the golden angle.
std::vector<glm::vec2> vogelDisc(int n) {
    std::vector<glm::vec2> disc;
    for (int k = 0; k < n; ++k) {
        const float r = std::sqrt((static_cast<float>(k) + 0.5f) / static_cast<float>(n)),
                    a = static_cast<float>(k) * 2.39996323f;
        disc.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    return disc;
}

// The rectangle of the plane y = height (world x and z, least and greatest) that the map of `v` reaches: its
// square carried along the light onto the plane. None for a light within about 1 degree of the horizon or
// below it, whose footprint is unbounded.
std::optional<std::pair<glm::vec2, glm::vec2>> mapFootprint(const ShadowView& v, float height) {
    const glm::vec3 towardLight = glm::transpose(v.rotation) * glm::vec3(0.0f, 0.0f, 1.0f);
    if (!(towardLight.y > 0.02f)) return std::nullopt;
    const glm::mat4 fromMap = glm::inverse(v.toMap);
    glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (int k = 0; k < 4; ++k) {
        const glm::vec4 q =
            fromMap * glm::vec4(static_cast<float>(k & 1), static_cast<float>(k >> 1), 0.5f, 1.0f);
        const glm::vec3 p = glm::vec3(q) / q.w;
        const glm::vec3 g = p + (height - p.y) / towardLight.y * towardLight;
        lo = glm::min(lo, glm::vec2(g.x, g.z));
        hi = glm::max(hi, glm::vec2(g.x, g.z));
    }
    return std::pair{lo, hi};
}

}  // namespace

void validate(const ShadowSettings& s) {
    auto check = [](int value, int lo, int hi, const char* name) {
        if (value < lo || value > hi)
            throw Error(std::string("shadow setting '") + name + "' must be between " + std::to_string(lo) +
                        " and " + std::to_string(hi) + " (got " + std::to_string(value) + ")");
    };
    check(s.lights, 0, kMaxShadowedLights, "lights");
    check(s.mapSize, 256, 8192, "mapSize");
    check(s.blockerSamples, 1, 64, "blockerSamples");
    check(s.filterSamples, 1, 64, "filterSamples");
}

ShadowMaps::ShadowMaps(const gpu::ShaderLibrary& shaders) : mDepth(shaders), mGroundProgram(shaders) {
    setSettings(ShadowSettings{});
    mDepthSampler = gpu::createSampler(GL_NEAREST, GL_CLAMP_TO_EDGE);
    mCompareSampler = gpu::createSampler(GL_LINEAR, GL_CLAMP_TO_EDGE);
    glSamplerParameteri(mCompareSampler.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glSamplerParameteri(mCompareSampler.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    // Outside the baked rectangle no map reaches: every light is visible there.
    mGroundSampler = gpu::createSampler(GL_LINEAR, GL_CLAMP_TO_BORDER);
    const glm::vec4 visible(1.0f);
    glSamplerParameterfv(mGroundSampler.id(), GL_TEXTURE_BORDER_COLOR, &visible.x);
}

void ShadowMaps::setSettings(const ShadowSettings& settings) {
    validate(settings);
    mSettings = settings;
    mBlockerDisc = vogelDisc(settings.blockerSamples);
    mFilterDisc = vogelDisc(settings.filterSamples);
    mDirty = true;
}

int ShadowMaps::count(std::size_t lights, const ObjectMesh& object) const {
    if (!object.present() || object.radius() <= 0.0f) return 0;
    return static_cast<int>(std::min(
        {lights, static_cast<std::size_t>(shader::MAX_LIGHTS), static_cast<std::size_t>(mSettings.lights)}));
}

void ShadowMaps::allocate(int size) {
    if (mTexture.id() && mSize == size) return;
    mTexture = gpu::createTexture(GL_TEXTURE_2D_ARRAY);
    glTextureStorage3D(mTexture.id(), 1, GL_DEPTH_COMPONENT32F, size, size, shader::MAX_SHADOWS);
    mFbos.clear();
    for (int layer = 0; layer < shader::MAX_SHADOWS; ++layer) {
        gpu::Framebuffer fbo = gpu::createFramebuffer();
        glNamedFramebufferTextureLayer(fbo.id(), GL_DEPTH_ATTACHMENT, mTexture.id(), 0, layer);
        glNamedFramebufferDrawBuffer(fbo.id(), GL_NONE);
        gpu::checkFramebuffer(fbo.id(), "shadow map");
        mFbos.push_back(std::move(fbo));
    }
    mSize = size;
}

void ShadowMaps::render(const ObjectMesh& object, const GroundReceiver& ground,
                        const std::vector<sh::Light>& lights, const glm::mat3& toEnv, bool ownMaterials,
                        std::uint64_t frame) {
    if (!mDirty) return;
    mDirty = false;
    mViews.clear();
    mGroundBaked = false;
    mDrawnFrame = frame;
    ++mVersion;
    const int n = count(lights.size(), object);
    if (n == 0) return;
    const int size = mSettings.mapSize;
    allocate(size);
    // The casters: the object, and the ground when set (it hides lights from below its plane).
    const float sceneRadius = ground.castingRadius(object.centre(), object.radius());
    const glm::mat4 groundMatrix = ground.model(object.centre());
    const glm::mat3 toWorld = glm::transpose(toEnv);
    glUseProgram(mDepth.program.id());
    glViewport(0, 0, size, size);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glEnable(GL_DEPTH_CLAMP);  // casters in front of the near plane still cast
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.5f, 2.0f);
    for (int i = 0; i < n; ++i) {
        const sh::Light& light = lights[static_cast<std::size_t>(i)];
        mViews.push_back(fitShadowView(glm::normalize(toWorld * light.direction), light.halfAngle(),
                                       object.centre(), object.radius(), sceneRadius, size));
        glBindFramebuffer(GL_FRAMEBUFFER, mFbos[static_cast<std::size_t>(i)].id());
        glClearDepth(1.0);
        glClear(GL_DEPTH_BUFFER_BIT);
        mDepth.lightViewProj.set(mViews.back().viewProj);
        mDepth.model.set(object.model());
        glBindVertexArray(object.vertexArray());
        glVertexAttrib4f(6, 1.0f, 1.0f, 1.0f, 1.0f);
        for (const io::Primitive& prim : object.primitives()) {
            // A cut-out casts the shadow its alpha leaves; an override makes every material opaque.
            const GpuMaterial& mat = object.material(prim);
            bindMaterial(mDepth.material, mat, ownMaterials);
            mDepth.baseAlpha.set(mat.baseColor.a);
            ObjectMesh::drawPrimitive(prim);
        }
        if (ground.present()) {
            mDepth.model.set(groundMatrix);
            bindMaterial(mDepth.material, GpuMaterial{}, false);
            ground.draw();
        }
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_DEPTH_CLAMP);
    gpu::checkGlError("Renderer: shadow maps");
}

void ShadowMaps::bakeGround(const GroundReceiver& ground, glm::vec3 objectCentre, std::uint64_t frame) {
    static_assert(shader::MAX_SHADOWS <= 4, "the baked visibility holds one light per channel");
    if (mGroundBaked || frame == mDrawnFrame || mViews.empty() || !ground.present() || ground.plane().proxy)
        return;
    const GroundPlane& g = ground.plane();
    const glm::vec2 centre(objectCentre.x, objectCentre.z);
    glm::vec2 lo = centre - 0.5f * g.size, hi = centre + 0.5f * g.size;
    glm::vec2 reachLo(std::numeric_limits<float>::infinity()),
        reachHi(-std::numeric_limits<float>::infinity());
    float texel = std::numeric_limits<float>::infinity();
    for (const ShadowView& v : mViews) {
        texel = std::min(texel, 2.0f * v.texel);
        const auto f = mapFootprint(v, g.height);
        reachLo = glm::min(reachLo, f ? f->first : lo);
        reachHi = glm::max(reachHi, f ? f->second : hi);
    }
    lo = glm::max(lo, reachLo), hi = glm::min(hi, reachHi);
    // (No map reaches the ground: one texel, every light visible.)
    const glm::vec2 extent = glm::max(hi - lo, glm::vec2(texel));
    const glm::ivec2 size =
        glm::clamp(glm::ivec2(glm::ceil(extent / texel)), glm::ivec2(1), glm::ivec2(kMaxGroundTexels));
    if (!mGroundTexture.id() || size != mGroundSize) {
        mGroundTexture = gpu::createTexture(GL_TEXTURE_2D);
        glTextureStorage2D(mGroundTexture.id(), 1, GL_RGBA8, size.x, size.y);
        mGroundFbo = gpu::createFramebuffer();
        glNamedFramebufferTexture(mGroundFbo.id(), GL_COLOR_ATTACHMENT0, mGroundTexture.id(), 0);
        gpu::checkFramebuffer(mGroundFbo.id(), "baked ground visibility");
        mGroundSize = size;
    }
    mGroundUv = glm::vec4(1.0f / extent, -lo / extent);
    glBindFramebuffer(GL_FRAMEBUFFER, mGroundFbo.id());
    glViewport(0, 0, size.x, size.y);
    // Every texel written as it is, whatever a caller (a UI) left on.
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_CULL_FACE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glUseProgram(mGroundProgram.program.id());
    bind(mGroundProgram.shadow);
    mGroundProgram.groundUv.set(mGroundUv);
    mGroundProgram.groundHeight.set(g.height);
    glBindVertexArray(mEmptyVao.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    unbind();
    mGroundBaked = true;
    gpu::checkGlError("Renderer: baked ground visibility");
}

void ShadowMaps::bindGround(const MeshProgram& p) const {
    p.groundUv.set(mGroundUv);
    glBindTextureUnit(shader::UNIT_GROUND_VISIBILITY, mGroundTexture.id());
    glBindSampler(shader::UNIT_GROUND_VISIBILITY, mGroundSampler.id());
}

void ShadowMaps::bind(const ShadowUniforms& p) const {
    const int n = static_cast<int>(mViews.size());
    p.count.set(n);
    if (n == 0) return;
    std::vector<glm::mat4> toMap;
    std::vector<glm::mat3> rotation;
    std::vector<glm::vec4> params;
    for (const ShadowView& v : mViews) {
        toMap.push_back(v.toMap);
        rotation.push_back(v.rotation);
        params.emplace_back(v.extent, v.range, v.tanHalfAngle, v.texel);
    }
    p.matrix.set(std::span<const glm::mat4>(toMap));
    p.rotation.set(std::span<const glm::mat3>(rotation));
    p.params.set(std::span<const glm::vec4>(params));
    p.blockerSamples.set(mSettings.blockerSamples);
    p.filterSamples.set(mSettings.filterSamples);
    p.blockerDisc.set(std::span<const glm::vec2>(mBlockerDisc));
    p.filterDisc.set(std::span<const glm::vec2>(mFilterDisc));
    glBindTextureUnit(shader::UNIT_SHADOW_DEPTH, mTexture.id());
    glBindTextureUnit(shader::UNIT_SHADOW_COMPARE, mTexture.id());
    glBindSampler(shader::UNIT_SHADOW_DEPTH, mDepthSampler.id());
    glBindSampler(shader::UNIT_SHADOW_COMPARE, mCompareSampler.id());
}

void ShadowMaps::unbind() {
    glBindSampler(shader::UNIT_SHADOW_DEPTH, 0);
    glBindSampler(shader::UNIT_SHADOW_COMPARE, 0);
    glBindSampler(shader::UNIT_GROUND_VISIBILITY, 0);
}

}  // namespace arlight::render
