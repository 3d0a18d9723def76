#pragma once
// ObjectMesh: the object on the GPU - its vertices (moving for a deforming mesh), primitives and
// materials, its world bounding sphere, and its per-vertex ambient occlusion (the ao module's surfels,
// on the GPU or the CPU reference), recomputed when the mesh or the options change.

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "Environment.h"
#include "GlUpload.h"
#include "SkyRegions.h"
#include "arlight/ao/GpuOcclusion.h"
#include "arlight/ao/Interreflection.h"
#include "arlight/ao/Occlusion.h"
#include "arlight/ao/RayTraced.h"
#include "arlight/ao/Surfels.h"
#include "arlight/gpu/Gl.h"
#include "arlight/io/Mesh.h"
#include "arlight/render/Renderer.h"
#include "arlight/sh/Basis.h"
#include "arlight/sh/Lights.h"

namespace arlight::render {

/// A material texture on the GPU: the texture and how it is read (io::TextureRef).
struct GpuTexture {
    gpu::Texture texture;
    int texCoord = 0;
    glm::mat3 transform{1.0f};
    GpuTexture() = default;
    explicit GpuTexture(const io::TextureRef& ref);
};

/// A material as the GPU draws it; textures by slot (ShaderInterface.h: TEX_BASE_COLOR, ...).
struct GpuMaterial {
    glm::vec4 baseColor{1.0f};
    float metallic = 0.0f, roughness = 0.5f, reflectance = 0.5f;
    glm::vec3 emissive{0.0f}, specularColor{1.0f};
    float occlusionStrength = 1.0f, normalScale = 1.0f;
    bool doubleSided = true;
    io::AlphaMode alphaMode = io::AlphaMode::Opaque;
    float alphaCutoff = 0.5f;
    std::array<GpuTexture, 5> textures;
    GpuMaterial() = default;
    explicit GpuMaterial(const io::Material& m);
};

struct MaterialUniforms;

/// Binds a material's textures to their units and sets how a program reads them and its alpha mode
/// (material.glsl); `own` false (a material override): no textures, opaque.
void bindMaterial(const MaterialUniforms& u, const GpuMaterial& m, bool own);

class ObjectMesh {
  public:
    void set(const io::Mesh& mesh, const glm::mat4& model);
    /// New vertex positions and normals (object space) of the same mesh; throws Error on a count mismatch.
    void updateVertices(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals);
    bool present() const { return mVao.id() != 0; }

    /// Whether the object's own materials are drawn (false under an override): the ambient occlusion
    /// then weights its emitters by what their alpha leaves (io::triangleOpacity), or treats all as opaque.
    void setOwnMaterials(bool own);

    void setAo(const AoOptions& options);
    const AoOptions& aoOptions() const { return mAo; }
    /// Whether AO runs on the GPU with the current options (Auto: not on a software rasteriser; never
    /// when ray traced).
    bool aoOnGpu() const;
    /// Whether the occlusion and the interreflection are ray traced (AoOptions::rays, AO on; Auto: until
    /// the mesh deforms).
    bool aoRayTraced() const {
        return mAo.enabled && (mAo.rays == AoRays::On || (mAo.rays == AoRays::Auto && !mDeforming));
    }
    /// The light the ray-traced occlusion is weighed by (AoOptions::rays): the residual environment
    /// (`toEnv`: world direction -> its direction), or none (nullptr: uniform). Weighs the last rays again
    /// (no rays are cast); the bounce follows at the next computeBounce.
    void setSky(const envmap::EnvMap* residual, const glm::mat3& toEnv);
    /// Whether the mesh or the options changed since the last computeAo.
    bool aoDirty() const { return mAoDirty && mSurfels && present(); }
    /// The per-vertex accessibility into the vertex array (attribute 3).
    void computeAo();
    /// The per-vertex accessibility (all 1 when AO is off).
    std::vector<float> readAo() const;

    /// The irradiance the object bounces onto itself (ao::bounceIrradiance, or GpuOcclusion::computeBounce
    /// where the AO runs on the GPU; AoOptions::interreflection bounces, none when 0 or AO is off) into the
    /// vertex array (attribute 7), from the AO of the last computeAo, `light` (the environment's), and the
    /// materials' diffuse albedo at each vertex (base colour factor and texture, 1 - metallic, vertex
    /// colour), or `override`'s. Each surfel's direct light is its accessibility times the residual's
    /// irradiance, plus each light's cap irradiance where a ray toward it meets none of the other surfels
    /// (ao::discVisibility).
    void computeBounce(const SkyLight& light, const std::optional<glm::vec3>& overrideAlbedo);
    /// The per-vertex interreflection of the last computeBounce (probe units; all 0 when off).
    std::vector<glm::vec3> readBounce() const;
    /// Whether the last computeBounce computed one (interreflection and AO on, a mesh).
    bool hasBounce() const { return !mBounceAlbedo.empty(); }
    /// Per surfel, the light the object's surfaces leave after the last computeBounce: albedo times
    /// (the occluded environment + the visible lights + the bounce, + with `groundLight` what the ground
    /// under it changes of its light: setGroundLight's); what lights a ground under it.
    std::vector<glm::vec3> surfelRadiosity(bool groundLight = false) const;
    /// Per surfel, the accessibility of the last computeAo (read back where the AO runs on the GPU; empty
    /// without surfels or with AO off).
    std::vector<float> surfelAccessibility() const;
    /// The light the ground under the object changes, per surfel (GroundReceiver::lightOnObject), into the
    /// vertex array (attribute 8, added to the interreflection's); empty: none.
    void setGroundLight(std::span<const glm::vec3> perSurfel);
    /// The per-vertex ground light of the last setGroundLight (all 0 when none).
    std::vector<glm::vec3> readGroundLight() const;
    /// The tree of the surfels' discs as the last computeAo left it (the AO's device's; built for the
    /// discs alone when ray traced).
    const ao::SurfelTree& bounceTree() const {
        return aoRayTraced() ? mRayTree : aoOnGpu() ? mGpuAo->tree() : mCpuAo.tree();
    }
    /// The interreflection settings of the AO options.
    ao::InterreflectionSettings bounceSettings() const;

    const ao::Surfels* surfels() const { return mSurfels ? &*mSurfels : nullptr; }
    const glm::mat4& model() const { return mModel; }
    glm::vec3 centre() const { return mCentre; }
    float radius() const { return mRadius; }
    GLuint vertexArray() const { return mVao.id(); }
    const std::vector<io::Primitive>& primitives() const { return mPrimitives; }
    /// Whether a material of the object has a texture (the shading then reads material textures).
    bool textured() const {
        return std::any_of(mMaterials.begin(), mMaterials.end(), [](const GpuMaterial& m) {
            return std::any_of(m.textures.begin(), m.textures.end(),
                               [](const GpuTexture& t) { return t.texture.id() != 0; });
        });
    }
    const GpuMaterial& material(const io::Primitive& p) const {
        return mMaterials[static_cast<std::size_t>(p.material)];
    }
    /// The centre of a primitive's bounding box (object space): the sort key of see-through primitives.
    glm::vec3 primitiveCentre(const io::Primitive& p) const {
        return mPrimitiveCentres[static_cast<std::size_t>(&p - mPrimitives.data())];
    }
    /// Draws one primitive of the bound vertex array.
    static void drawPrimitive(const io::Primitive& p);

  private:
    void upload(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals);
    void placeInWorld(std::span<const glm::vec3> positions);
    gpu::VertexArray mVao;
    gpu::Buffer mVertices, mIndices;
    StaticAttributes mAttributes;
    std::size_t mVertexCount = 0;
    std::vector<io::Primitive> mPrimitives;
    std::vector<glm::vec3> mPrimitiveCentres;
    std::vector<std::uint32_t> mIndexCopy;  // the primitives' centres follow a deforming mesh
    std::vector<float> mOpacity;            // per triangle (io::triangleOpacity)
    bool mOwnMaterials = true;
    void buildSurfels();
    std::vector<GpuMaterial> mMaterials;
    glm::mat4 mModel{1.0f};
    glm::vec3 mCentre{0.0f};
    float mRadius = 0.0f;
    std::vector<glm::vec3> mWorld;
    // Ambient occlusion: surfels in world space.
    AoOptions mAo;
    std::optional<ao::Surfels> mSurfels;
    bool mAoDirty = true;
    bool mDeforming = false;  // updateVertices since set
    std::unique_ptr<ao::GpuOcclusion> mGpuAo;
    ao::Occlusion mCpuAo;
    gpu::Buffer mCpuAoBuffer;
    std::vector<float> mCpuAoValues;
    std::vector<float> mCpuAoSurfels;  // the CPU AO's per-surfel result (ray traced: weighed by the sky)
    // Ray traced (AoOptions::rays): the rays' counts per sky region and front-face hits, the sky
    // they are weighed by, and the surfels' disc tree (for the ground's rays toward the lights).
    void traceAo();
    void weighRays();
    std::vector<glm::vec3> visibleLights(const SkyLight& light, const ao::SurfelTree& tree) const;
    ao::RayTraceResult mRays;
    SkyRegions mSky;
    ao::SurfelTree mRayTree;
    void uploadCpuAo();
    void uploadCpuBounce();
    // Interreflection: the per-surfel albedo; the CPU result's per-vertex buffer (the GPU keeps its own).
    void computeVertexAlbedo(const io::Mesh& mesh);
    std::vector<glm::vec3> surfelAlbedo(const std::optional<glm::vec3>& overrideAlbedo) const;
    std::vector<glm::vec3> mVertexAlbedo;  // per mesh vertex (computeVertexAlbedo)
    std::vector<glm::vec3> mBounceAlbedo, mBounceEnv, mBounceLights, mBounceSurfels;  // per surfel
    gpu::Buffer mBounceBuffer;
    std::vector<glm::vec3> mBounceValues;
    gpu::Buffer mGroundLightBuffer;
    std::vector<glm::vec3> mGroundLight;         // per vertex (setGroundLight)
    std::vector<glm::vec3> mGroundLightSurfels;  // per surfel
};

}  // namespace arlight::render
