#include "ObjectMesh.h"

#include <algorithm>
#include <limits>
#include <string>

#include "GlUpload.h"
#include "arlight/core/Error.h"
#include "arlight/gpu/Context.h"

namespace arlight::render {

void ObjectMesh::upload(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) {
    const std::vector<float> interleaved = interleaveVertices(positions, normals, mUvs);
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
}

void ObjectMesh::set(const io::Mesh& mesh, const glm::mat4& model) {
    mModel = model;
    mUvs = mesh.uvs;
    mUvs.resize(mesh.positions.size(), glm::vec2(0.0f));
    mVertices.reset();
    upload(mesh.positions, mesh.normals);
    mIndices = gpu::createBuffer(std::max<std::size_t>(mesh.indices.size(), 1) * sizeof(std::uint32_t),
                                 mesh.indices.empty() ? nullptr : mesh.indices.data());
    mVao = meshVertexArray(mVertices.id(), mIndices.id());  // accessibility bound by computeAo
    placeInWorld(mesh.positions);
    mSurfels.emplace(mWorld, mesh.indices);
    mCpuAo.invalidateTopology();
    if (mGpuAo) mGpuAo->invalidateTopology();
    mAoDirty = true;
    mPrimitives = mesh.primitives;
    mMaterials.clear();
    for (const io::Material& src : mesh.materials) {
        GpuMaterial g;
        g.baseColor = src.baseColor;
        g.metallic = src.metallic;
        g.roughness = src.roughness;
        if (src.baseColorTexture) g.baseColorTex = uploadTexture2D(*src.baseColorTexture, true);
        if (src.metallicRoughnessTexture)
            g.metalRoughTex = uploadTexture2D(*src.metallicRoughnessTexture, true);
        g.emissive = src.emissive;
        if (src.emissiveTexture) g.emissiveTex = uploadTexture2D(*src.emissiveTexture, true);
        g.occlusionStrength = src.occlusionStrength;
        g.doubleSided = src.doubleSided;
        if (src.occlusionTexture) g.occlusionTex = uploadTexture2D(*src.occlusionTexture, true);
        mMaterials.push_back(std::move(g));
    }
    gpu::checkGlError("Renderer::setMesh");
}

void ObjectMesh::updateVertices(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) {
    if (!mSurfels || positions.size() != mUvs.size() || normals.size() != positions.size())
        throw Error("Renderer: updateMeshVertices needs the vertex count of the mesh given to setMesh (" +
                    std::to_string(mUvs.size()) + "), got " + std::to_string(positions.size()));
    upload(positions, normals);
    placeInWorld(positions);
    mSurfels->update(mWorld);
    mAoDirty = true;
}

void ObjectMesh::setAo(const AoOptions& options) {
    ao::validate(options.settings);
    mAo = options;
    mAoDirty = true;
}

bool ObjectMesh::aoOnGpu() const {
    if (mAo.device != AoDevice::Auto) return mAo.device == AoDevice::Gpu;
    static const bool software = [] {
        const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
        const std::string name = r ? r : "";
        return name.find("llvmpipe") != std::string::npos || name.find("softpipe") != std::string::npos ||
               name.find("SwiftShader") != std::string::npos;
    }();
    return !software;
}

void ObjectMesh::computeAo() {
    const GLuint vao = mVao.id();
    if (!mAo.enabled) {
        glDisableVertexArrayAttrib(vao, 3);
    } else if (aoOnGpu()) {
        if (!mGpuAo) mGpuAo = std::make_unique<ao::GpuOcclusion>();
        mGpuAo->setSettings(mAo.settings);
        mGpuAo->compute(*mSurfels);
        glVertexArrayVertexBuffer(vao, 1, mGpuAo->vertexBuffer(), 0, sizeof(float));
        glEnableVertexArrayAttrib(vao, 3);
    } else {
        mCpuAo.setSettings(mAo.settings);
        mCpuAoValues = mSurfels->toVertices(mCpuAo.compute(*mSurfels));
        const std::size_t bytes = std::max<std::size_t>(mCpuAoValues.size(), 1) * sizeof(float);
        mCpuAoBuffer = gpu::createBuffer(bytes, mCpuAoValues.empty() ? nullptr : mCpuAoValues.data());
        glVertexArrayVertexBuffer(vao, 1, mCpuAoBuffer.id(), 0, sizeof(float));
        glEnableVertexArrayAttrib(vao, 3);
    }
    mAoDirty = false;
    gpu::checkGlError("Renderer::computeAo");
}

std::vector<float> ObjectMesh::readAo() const {
    const std::size_t n = mUvs.size();
    if (!mAo.enabled || !mSurfels) return std::vector<float>(n, 1.0f);
    if (!aoOnGpu()) return mCpuAoValues;
    std::vector<float> out(n);
    if (n)
        glGetNamedBufferSubData(mGpuAo->vertexBuffer(), 0, static_cast<GLsizeiptr>(n * sizeof(float)),
                                out.data());
    return out;
}

void ObjectMesh::drawPrimitive(const io::Primitive& p) {
    glDrawElements(
        GL_TRIANGLES, static_cast<GLsizei>(p.indexCount), GL_UNSIGNED_INT,
        reinterpret_cast<const void*>(static_cast<std::uintptr_t>(p.firstIndex) * sizeof(std::uint32_t)));
}

}  // namespace arlight::render
