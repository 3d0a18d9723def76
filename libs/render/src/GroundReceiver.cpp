#include "GroundReceiver.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "GlUpload.h"
#include "arlight/ao/RayTraced.h"
#include "arlight/core/Error.h"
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
    mAo.assign(plane.positions.size(), 1.0f);
    mAoDirty = true;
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
    gpu::checkGlError("Renderer::setGround");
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

void GroundReceiver::computeAo(const ao::Surfels* surfels, glm::vec3 centre, float radius) {
    if (!mGround || !mAoDirty) return;
    mAoDirty = false;
    mAo.assign(mLocal.size(), 1.0f);
    if (surfels && !surfels->empty()) {
        // Rays from the grid vertices against the object (cosine-weighted, 256 each: a ray is 0.4%), for
        // the vertices within 10 bounding radii of the object's centre; beyond, a sphere of that radius
        // hides at most (1/10)^3 = 0.1% of the sky, and they keep 1.
        const glm::mat4 toWorld = model(centre);
        std::vector<glm::vec3> points, normals;
        std::vector<std::size_t> which;
        for (std::size_t i = 0; i < mLocal.size(); ++i) {
            const glm::vec3 p = glm::vec3(toWorld * glm::vec4(mLocal[i], 1.0f));
            if (glm::length(p - centre) > 10.0f * radius) continue;
            points.push_back(p);
            normals.push_back(mNormals[i]);
            which.push_back(i);
        }
        ao::RayTraceSettings st;
        st.rays = 256;
        const std::vector<float> near =
            ao::rayTracedAccessibilityAt(*surfels, points, normals, st).accessibility;
        for (std::size_t k = 0; k < which.size(); ++k) mAo[which[k]] = near[k];
    }
    glNamedBufferSubData(mAoBuffer.id(), 0, static_cast<GLsizeiptr>(mAo.size() * sizeof(float)), mAo.data());
}

void GroundReceiver::draw() const {
    glBindVertexArray(mVao.id());
    glDrawElements(GL_TRIANGLES, mIndexCount, GL_UNSIGNED_INT, nullptr);
}

}  // namespace arlight::render
