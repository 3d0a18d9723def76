#pragma once
// GroundReceiver: the ground under the object (render::GroundPlane) on the GPU - a grid (or a proxy mesh
// of the real surroundings) that is drawn shaded or, as a shadow catcher, multiplies what is behind it -
// and its per-vertex accessibility, ray traced against the object's surfels (ao::rayTracedAccessibilityAt).

#include <optional>
#include <vector>

#include "arlight/ao/Surfels.h"
#include "arlight/gpu/Gl.h"
#include "arlight/render/Renderer.h"

namespace arlight::render {

class GroundReceiver {
  public:
    /// Sets the ground or none; throws Error on a bad plane or proxy.
    void set(std::optional<GroundPlane> ground);
    bool present() const { return mGround.has_value(); }
    const GroundPlane& plane() const { return *mGround; }
    /// Ground -> world: under the object's centre at the plane's height (a proxy is in world coordinates).
    glm::mat4 model(glm::vec3 objectCentre) const;
    /// The radius about `centre` that holds the ground's casting part (for the shadow maps' depth range).
    float castingRadius(glm::vec3 centre, float objectRadius) const;
    /// The object moved or its AO changed: the ground's AO is redone at the next computeAo.
    void invalidateAo() { mAoDirty = true; }
    /// Recomputes the accessibility if invalidated (1 everywhere without `surfels`).
    void computeAo(const ao::Surfels* surfels, glm::vec3 centre, float radius);
    /// The per-vertex accessibility (grid or proxy order).
    const std::vector<float>& ao() const { return mAo; }
    /// Draws the ground's triangles with the bound program.
    void draw() const;

  private:
    std::optional<GroundPlane> mGround;
    gpu::VertexArray mVao;
    gpu::Buffer mVertices, mIndices, mAoBuffer;
    GLsizei mIndexCount = 0;
    std::vector<glm::vec3> mLocal, mNormals;  // grid (or proxy) vertices and normals, ground space
    std::vector<float> mAo;
    bool mAoDirty = true;
};

}  // namespace arlight::render
