#include "ObjectMesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "GlUpload.h"
#include "Programs.h"
#include "ShaderInterface.h"
#include "arlight/core/Error.h"
#include "arlight/core/Parallel.h"
#include "arlight/gpu/Context.h"

namespace arlight::render {

GpuTexture::GpuTexture(const io::TextureRef& ref) : texCoord(ref.texCoord), transform(ref.transform) {
    if (ref) texture = uploadTexture2D(ref);
}

GpuMaterial::GpuMaterial(const io::Material& m)
    : baseColor(m.baseColor),
      metallic(m.metallic),
      roughness(m.roughness),
      // Filament's reflectance parameter: f0 = 0.16 reflectance^2.
      reflectance(std::sqrt(std::max(m.specularF0, 0.0f) / 0.16f)),
      emissive(m.emissive),
      specularColor(m.specularColor),
      occlusionStrength(m.occlusionStrength),
      normalScale(m.normalScale),
      doubleSided(m.doubleSided),
      alphaMode(m.alphaMode),
      alphaCutoff(m.alphaCutoff) {
    textures[shader::TEX_BASE_COLOR] = GpuTexture(m.baseColorTexture);
    textures[shader::TEX_METAL_ROUGH] = GpuTexture(m.metallicRoughnessTexture);
    textures[shader::TEX_NORMAL] = GpuTexture(m.normalTexture);
    textures[shader::TEX_OCCLUSION] = GpuTexture(m.occlusionTexture);
    textures[shader::TEX_EMISSIVE] = GpuTexture(m.emissiveTexture);
}

void bindMaterial(const MaterialUniforms& u, const GpuMaterial& m, bool own) {
    static_assert(static_cast<int>(io::AlphaMode::Mask) == shader::ALPHA_MASK &&
                  static_cast<int>(io::AlphaMode::Blend) == shader::ALPHA_BLEND);
    constexpr int units[shader::TEX_SLOTS] = {shader::UNIT_BASE_COLOR, shader::UNIT_METAL_ROUGH,
                                              shader::UNIT_NORMAL, shader::UNIT_OCCLUSION,
                                              shader::UNIT_EMISSIVE};
    std::array<int, shader::TEX_SLOTS> on{}, set{};
    std::array<glm::mat3, shader::TEX_SLOTS> transform{};
    for (int k = 0; k < shader::TEX_SLOTS; ++k) {
        const GpuTexture& t = m.textures[static_cast<std::size_t>(k)];
        const bool use = own && t.texture.id() != 0;
        on[static_cast<std::size_t>(k)] = use ? 1 : 0;
        set[static_cast<std::size_t>(k)] = t.texCoord;
        transform[static_cast<std::size_t>(k)] = t.transform;
        if (use) glBindTextureUnit(static_cast<GLuint>(units[k]), t.texture.id());
    }
    u.texOn.set(std::span<const int>(on));
    u.texSet.set(std::span<const int>(set));
    u.texTransform.set(std::span<const glm::mat3>(transform));
    u.alphaMode.set(own ? static_cast<int>(m.alphaMode) : shader::ALPHA_OPAQUE);
    u.alphaCutoff.set(m.alphaCutoff);
}

void ObjectMesh::upload(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) {
    const std::vector<float> interleaved = interleaveVertices(positions, normals, mAttributes);
    // Same size (a deforming mesh): update in place, so the vertex array keeps its binding.
    const std::size_t bytes = std::max<std::size_t>(interleaved.size(), 1) * sizeof(float);
    GLint size = 0;
    if (mVertices.id()) glGetNamedBufferParameteriv(mVertices.id(), GL_BUFFER_SIZE, &size);
    if (mVertices.id() && static_cast<std::size_t>(size) == bytes && !interleaved.empty())
        glNamedBufferSubData(mVertices.id(), 0, static_cast<GLsizeiptr>(bytes), interleaved.data());
    else
        mVertices = gpu::createBuffer(bytes, interleaved.empty() ? nullptr : interleaved.data());
}

// World positions and the bounding sphere (the shadow maps' fit).
void ObjectMesh::placeInWorld(std::span<const glm::vec3> positions) {
    mWorld.resize(positions.size());
    for (std::size_t i = 0; i < mWorld.size(); ++i)
        mWorld[i] = glm::vec3(mModel * glm::vec4(positions[i], 1.0f));
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const glm::vec3& p : mWorld) lo = glm::min(lo, p), hi = glm::max(hi, p);
    mCentre = mWorld.empty() ? glm::vec3(0.0f) : 0.5f * (lo + hi);
    mRadius = 0.0f;
    for (const glm::vec3& p : mWorld) mRadius = std::max(mRadius, glm::length(p - mCentre));
    mPrimitiveCentres.clear();
    for (const io::Primitive& prim : mPrimitives) {
        glm::vec3 plo(std::numeric_limits<float>::max()), phi(-std::numeric_limits<float>::max());
        for (std::uint32_t k = 0; k < prim.indexCount; ++k) {
            const glm::vec3& p = positions[mIndexCopy[prim.firstIndex + k]];
            plo = glm::min(plo, p), phi = glm::max(phi, p);
        }
        mPrimitiveCentres.push_back(prim.indexCount ? 0.5f * (plo + phi) : glm::vec3(0.0f));
    }
}

void ObjectMesh::set(const io::Mesh& mesh, const glm::mat4& model) {
    mModel = model;
    mAttributes = StaticAttributes::of(mesh);
    mVertexCount = mesh.positions.size();
    mDeforming = false;
    mGroundLight.clear();
    mVertices.reset();
    upload(mesh.positions, mesh.normals);
    mIndices = gpu::createBuffer(std::max<std::size_t>(mesh.indices.size(), 1) * sizeof(std::uint32_t),
                                 mesh.indices.empty() ? nullptr : mesh.indices.data());
    mVao = meshVertexArray(mVertices.id(), mIndices.id());  // accessibility bound by computeAo
    mPrimitives = mesh.primitives;
    mIndexCopy = mesh.indices;
    placeInWorld(mesh.positions);
    mOpacity = io::triangleOpacity(mesh);
    computeVertexAlbedo(mesh);
    buildSurfels();
    mMaterials.clear();
    for (const io::Material& src : mesh.materials) mMaterials.emplace_back(src);
    gpu::checkGlError("Renderer::setMesh");
}

void ObjectMesh::buildSurfels() {
    mSurfels.emplace(mWorld, mIndexCopy,
                     mOwnMaterials ? std::span<const float>(mOpacity) : std::span<const float>());
    mCpuAo.invalidateTopology();
    if (mGpuAo) mGpuAo->invalidateTopology();
    mAoDirty = true;
}

void ObjectMesh::setOwnMaterials(bool own) {
    if (own == mOwnMaterials) return;
    mOwnMaterials = own;
    if (present()) buildSurfels();
}

void ObjectMesh::updateVertices(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) {
    if (!mSurfels || positions.size() != mVertexCount || normals.size() != positions.size())
        throw Error("Renderer: updateMeshVertices needs the vertex count of the mesh given to setMesh (" +
                    std::to_string(mVertexCount) + "), got " + std::to_string(positions.size()));
    upload(positions, normals);
    placeInWorld(positions);
    mSurfels->update(mWorld);
    mAoDirty = true;
    mDeforming = true;
}

void ObjectMesh::setAo(const AoOptions& options) {
    ao::validate(options.settings);
    if (options.interreflection < 0 || options.interreflection > 2)
        throw Error("ao: interreflection must be 0 (off), 1 or 2 bounces (got " +
                    std::to_string(options.interreflection) + ")");
    if (options == mAo) return;  // (the viewer sets it with every control)
    mAo = options;
    mAoDirty = true;
}

bool ObjectMesh::aoOnGpu() const {
    if (aoRayTraced()) return false;
    if (mAo.device != AoDevice::Auto) return mAo.device == AoDevice::Gpu;
    static const bool software = gpu::softwareRenderer();
    return !software;
}

void ObjectMesh::computeAo() {
    const GLuint vao = mVao.id();
    if (!mAo.enabled) {
        glDisableVertexArrayAttrib(vao, 3);
    } else if (aoRayTraced()) {
        traceAo();
    } else if (aoOnGpu()) {
        if (!mGpuAo) mGpuAo = std::make_unique<ao::GpuOcclusion>();
        mGpuAo->setSettings(mAo.settings);
        mGpuAo->compute(*mSurfels);
        glVertexArrayVertexBuffer(vao, 1, mGpuAo->vertexBuffer(), 0, sizeof(float));
        glEnableVertexArrayAttrib(vao, 3);
    } else {
        mCpuAo.setSettings(mAo.settings);
        mCpuAoSurfels = mCpuAo.compute(*mSurfels);
        uploadCpuAo();
    }
    mAoDirty = false;
    gpu::checkGlError("Renderer::computeAo");
}

void ObjectMesh::uploadCpuAo() {
    const GLuint vao = mVao.id();
    mCpuAoValues = mSurfels->toVertices(mCpuAoSurfels);
    const std::size_t bytes = std::max<std::size_t>(mCpuAoValues.size(), 1) * sizeof(float);
    mCpuAoBuffer = gpu::createBuffer(bytes, mCpuAoValues.empty() ? nullptr : mCpuAoValues.data());
    glVertexArrayVertexBuffer(vao, 1, mCpuAoBuffer.id(), 0, sizeof(float));
    glEnableVertexArrayAttrib(vao, 3);
}

void ObjectMesh::traceAo() {
    // kObjectRays cosine-weighted rays a surfel against the object's triangles, counted per sky region
    // (weighed by the sky's light: weighRays), their front-face hits kept for the bounces (computeBounce).
    ao::RayTraceSettings st;
    st.rays = kObjectRays;
    SkyRegions::countIn(st);
    st.recordHits = true;
    mRays = ao::rayTracedAccessibility(*mSurfels, st);
    mRayTree.build(*mSurfels);
    weighRays();
}

void ObjectMesh::weighRays() {
    constexpr auto kBins = static_cast<std::size_t>(SkyRegions::kCount);
    const std::span<const float> seen(mRays.binned), blocked(mRays.binnedBlocked);
    mCpuAoSurfels.resize(mRays.accessibility.size());
    for (std::size_t i = 0; i < mCpuAoSurfels.size(); ++i)
        mCpuAoSurfels[i] = mSky.accessibility(seen.subspan(kBins * i, kBins),
                                              blocked.subspan(kBins * i, kBins), mRays.accessibility[i]);
    uploadCpuAo();
}

void ObjectMesh::setSky(const envmap::EnvMap* residual, const glm::mat3& toEnv) {
    mSky.set(residual, toEnv);
    if (aoRayTraced() && !mAoDirty && mSurfels && mRays.accessibility.size() == mSurfels->size()) weighRays();
}

std::vector<float> ObjectMesh::readAo() const {
    const std::size_t n = mVertexCount;
    if (!mAo.enabled || !mSurfels) return std::vector<float>(n, 1.0f);
    if (!aoOnGpu()) return mCpuAoValues;
    std::vector<float> out(n);
    if (n)
        glGetNamedBufferSubData(mGpuAo->vertexBuffer(), 0, static_cast<GLsizeiptr>(n * sizeof(float)),
                                out.data());
    return out;
}

// Each vertex's diffuse albedo for the interreflection: its material's base colour times the base colour
// texture's texel at the vertex (nearest: a CPU estimate; the GPU filters), times (1 - metallic), and the
// vertex colour (the first primitive that uses the vertex decides).
void ObjectMesh::computeVertexAlbedo(const io::Mesh& mesh) {
    mVertexAlbedo.assign(mesh.positions.size(), glm::vec3(-1.0f));
    const auto uvOf = [&](std::uint32_t v, int set) {
        const auto& uvs = set == 1 && !mesh.uvs1.empty() ? mesh.uvs1 : mesh.uvs;
        return v < uvs.size() ? uvs[v] : glm::vec2(0.0f);
    };
    for (const io::Primitive& prim : mesh.primitives) {
        const io::Material& m = mesh.materials[static_cast<std::size_t>(prim.material)];
        for (std::uint32_t k = 0; k < prim.indexCount; ++k) {
            const std::uint32_t v = mesh.indices[prim.firstIndex + k];
            if (mVertexAlbedo[v].x >= 0.0f) continue;
            glm::vec3 albedo = glm::vec3(m.baseColor);
            float metallic = m.metallic;
            if (m.baseColorTexture)
                albedo *= glm::vec3(m.baseColorTexture.nearest(uvOf(v, m.baseColorTexture.texCoord)));
            if (m.metallicRoughnessTexture)
                metallic *=
                    m.metallicRoughnessTexture.nearest(uvOf(v, m.metallicRoughnessTexture.texCoord)).b;
            if (v < mesh.colors.size()) albedo *= glm::vec3(mesh.colors[v]);
            mVertexAlbedo[v] = glm::clamp(albedo * (1.0f - metallic), 0.0f, 1.0f);
        }
    }
    for (glm::vec3& a : mVertexAlbedo)
        if (a.x < 0.0f) a = glm::vec3(0.0f);  // used by no triangle
}

std::vector<glm::vec3> ObjectMesh::surfelAlbedo(const std::optional<glm::vec3>& overrideAlbedo) const {
    const std::size_t n = mSurfels->size();
    if (overrideAlbedo) return std::vector<glm::vec3>(n, glm::clamp(*overrideAlbedo, 0.0f, 1.0f));
    std::vector<glm::vec3> sum(n, glm::vec3(0.0f));
    std::vector<int> count(n, 0);
    const auto& v2s = mSurfels->vertexToSurfel();
    for (std::size_t v = 0; v < v2s.size(); ++v) sum[v2s[v]] += mVertexAlbedo[v], ++count[v2s[v]];
    for (std::size_t i = 0; i < n; ++i)
        sum[i] = count[i] ? sum[i] / static_cast<float>(count[i]) : glm::vec3(0.0f);
    return sum;
}

void ObjectMesh::computeBounce(const SkyLight& light, const std::optional<glm::vec3>& overrideAlbedo) {
    const GLuint vao = mVao.id();
    mBounceValues.clear();
    mBounceAlbedo.clear();
    if (!mAo.enabled || mAo.interreflection == 0 || !mSurfels || mSurfels->empty()) {
        glDisableVertexArrayAttrib(vao, 7);
        return;
    }
    const ao::Surfels& s = *mSurfels;
    const bool gpu = aoOnGpu();
    // The tree of the AO just computed (refitted to these surfels), on either device.
    const ao::SurfelTree& tree = bounceTree();
    // Each surfel's light before the occlusion: the residual's irradiance, and the lights' where a ray
    // toward them leaves the model.
    mBounceEnv.resize(s.size());
    parallelFor(
        static_cast<std::int64_t>(s.size()),
        [&](std::int64_t i) {
            const glm::vec3 nEnv = light.toEnv * s.normal(static_cast<std::size_t>(i));
            mBounceEnv[static_cast<std::size_t>(i)] = light.ambient(nEnv);
        },
        256);
    mBounceLights = visibleLights(light, tree);
    const ao::InterreflectionSettings st = bounceSettings();
    mBounceAlbedo = surfelAlbedo(overrideAlbedo);
    if (aoRayTraced()) {
        // Each bounce's radiosity gathered where the surfels' rays met the object's front faces.
        std::vector<glm::vec3> radiosity(s.size());
        mBounceSurfels.assign(s.size(), glm::vec3(0.0f));
        for (int b = 0; b < st.bounces; ++b) {
            for (std::size_t i = 0; i < s.size(); ++i)
                radiosity[i] = mBounceAlbedo[i] *
                               (mCpuAoSurfels[i] * mBounceEnv[i] + mBounceLights[i] + mBounceSurfels[i]);
            mBounceSurfels = ao::bounceFromHits(s, mRays, radiosity);
        }
        uploadCpuBounce();
    } else if (gpu) {
        mGpuAo->computeBounce(mBounceAlbedo, mBounceEnv, mBounceLights, st);
        glVertexArrayVertexBuffer(vao, 2, mGpuAo->bounceVertexBuffer(), 0, sizeof(glm::vec4));
    } else {
        std::vector<glm::vec3> direct(s.size());
        for (std::size_t i = 0; i < s.size(); ++i)
            direct[i] = mCpuAoSurfels[i] * mBounceEnv[i] + mBounceLights[i];
        mBounceSurfels =
            ao::bounceIrradiance(s, tree, mCpuAoSurfels, direct, mBounceAlbedo, st, &mCpuAo.interactions());
        uploadCpuBounce();
    }
    glEnableVertexArrayAttrib(vao, 7);
    gpu::checkGlError("Renderer::computeBounce");
}

void ObjectMesh::uploadCpuBounce() {
    const auto& v2s = mSurfels->vertexToSurfel();
    mBounceValues.resize(v2s.size());
    for (std::size_t v = 0; v < v2s.size(); ++v) mBounceValues[v] = mBounceSurfels[v2s[v]];
    const std::size_t bytes = std::max<std::size_t>(mBounceValues.size(), 1) * sizeof(glm::vec3);
    mBounceBuffer = gpu::createBuffer(bytes, mBounceValues.data());
    glVertexArrayVertexBuffer(mVao.id(), 2, mBounceBuffer.id(), 0, sizeof(glm::vec3));
}

std::vector<glm::vec3> ObjectMesh::visibleLights(const SkyLight& light, const ao::SurfelTree& tree) const {
    const ao::Surfels& s = *mSurfels;
    const glm::mat3 toWorld = glm::transpose(light.toEnv);
    std::vector<glm::vec3> out(s.size(), glm::vec3(0.0f));
    if (!aoRayTraced()) {  // a ray toward each light against the other surfels' discs
        parallelFor(
            static_cast<std::int64_t>(s.size()),
            [&](std::int64_t ii) {
                const auto i = static_cast<std::uint32_t>(ii);
                const glm::vec3 nEnv = light.toEnv * s.normal(i);
                for (const sh::Light& l : light.lights)
                    out[i] +=
                        sh::capIrradiance(l, nEnv) * ao::discVisibility(s, tree, i, toWorld * l.direction);
            },
            64);
        return out;
    }
    // Ray traced: toward each light's centre against the object's triangles, from where the AO's rays leave
    // (a light below the surfel's tangent plane is not seen, as discVisibility).
    std::vector<glm::vec3> from, along;
    std::vector<std::pair<std::size_t, std::size_t>> cast;  // (surfel, light)
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t k = 0; k < light.lights.size(); ++k) {
            const glm::vec3 d = glm::normalize(toWorld * light.lights[k].direction), n = s.normal(i);
            if (glm::dot(d, n) <= 0.0f) continue;
            from.push_back(ao::rayOrigin(s, i));
            along.push_back(d), cast.emplace_back(i, k);
        }
    const std::vector<float> seen = ao::rayTracedVisibility(s, from, along);
    for (std::size_t r = 0; r < cast.size(); ++r)
        if (seen[r] > 0.0f)
            out[cast[r].first] +=
                sh::capIrradiance(light.lights[cast[r].second], light.toEnv * s.normal(cast[r].first));
    return out;
}

ao::InterreflectionSettings ObjectMesh::bounceSettings() const {
    ao::InterreflectionSettings st;
    st.bounces = std::max(1, mAo.interreflection);
    st.opening = mAo.settings.opening;
    st.blendBand = mAo.settings.blendBand;
    return st;
}

std::vector<glm::vec3> ObjectMesh::surfelRadiosity(bool groundLight) const {
    if (!hasBounce()) return {};
    const bool gpu = aoOnGpu();
    // The GPU's accessibility and bounce are read back (the ground's bounce runs on the CPU).
    const std::vector<float> acc = gpu ? mGpuAo->read() : mCpuAoSurfels;
    const std::vector<glm::vec3> bounce = gpu ? mGpuAo->readBounce() : mBounceSurfels;
    std::vector<glm::vec3> out(acc.size());
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = mBounceAlbedo[i] * (acc[i] * mBounceEnv[i] + mBounceLights[i] + bounce[i]);
    if (groundLight && mGroundLightSurfels.size() == out.size())
        for (std::size_t i = 0; i < out.size(); ++i) out[i] += mBounceAlbedo[i] * mGroundLightSurfels[i];
    return out;
}

std::vector<float> ObjectMesh::surfelAccessibility() const {
    if (!mAo.enabled || !mSurfels || mSurfels->empty()) return {};
    if (aoRayTraced()) return mRays.accessibility;  // (unweighed: what the object hides of the ground)
    return aoOnGpu() ? mGpuAo->read() : mCpuAoSurfels;
}

void ObjectMesh::setGroundLight(std::span<const glm::vec3> perSurfel) {
    const GLuint vao = mVao.id();
    mGroundLight.clear();
    mGroundLightSurfels.clear();
    if (!present()) return;
    if (perSurfel.empty() || !mSurfels || perSurfel.size() != mSurfels->size()) {
        glDisableVertexArrayAttrib(vao, 8);
        return;
    }
    mGroundLightSurfels.assign(perSurfel.begin(), perSurfel.end());
    const auto& v2s = mSurfels->vertexToSurfel();
    mGroundLight.resize(v2s.size());
    for (std::size_t v = 0; v < v2s.size(); ++v) mGroundLight[v] = perSurfel[v2s[v]];
    mGroundLightBuffer = gpu::createBuffer(mGroundLight.size() * sizeof(glm::vec3), mGroundLight.data());
    glVertexArrayVertexBuffer(vao, 3, mGroundLightBuffer.id(), 0, sizeof(glm::vec3));
    glEnableVertexArrayAttrib(vao, 8);
    gpu::checkGlError("Renderer::groundLight");
}

std::vector<glm::vec3> ObjectMesh::readGroundLight() const {
    return mGroundLight.empty() ? std::vector<glm::vec3>(mVertexCount, glm::vec3(0.0f)) : mGroundLight;
}

std::vector<glm::vec3> ObjectMesh::readBounce() const {
    const std::size_t n = mVertexCount;
    if (!mAo.enabled || mAo.interreflection == 0 || !mSurfels || mSurfels->empty())
        return std::vector<glm::vec3>(n, glm::vec3(0.0f));
    if (!aoOnGpu()) return mBounceValues;
    std::vector<glm::vec4> raw(n);
    if (n)
        glGetNamedBufferSubData(mGpuAo->bounceVertexBuffer(), 0,
                                static_cast<GLsizeiptr>(n * sizeof(glm::vec4)), raw.data());
    return std::vector<glm::vec3>(raw.begin(), raw.end());
}

void ObjectMesh::drawPrimitive(const io::Primitive& p) {
    glDrawElements(
        GL_TRIANGLES, static_cast<GLsizei>(p.indexCount), GL_UNSIGNED_INT,
        reinterpret_cast<const void*>(static_cast<std::uintptr_t>(p.firstIndex) * sizeof(std::uint32_t)));
}

}  // namespace arlight::render
