#pragma once
// Renderer: the image-based-lighting frame on OpenGL 4.5, an explicit list of named passes (framePasses(),
// each with the resources it reads and writes; the names are the timing's):
//   sh projection      the residual probe onto 9 SH coefficients on the GPU (sh::GpuProjection: the
//                      paper's uniform N x N sampling or the exact per-texel sum, plus the lights' cap
//                      mismatch (sh/Lights.h) and, under a ground, the ground below the horizon in place
//                      of the probe's lower hemisphere (GroundPlane::lightsObject), clamped-cosine
//                      factors, optional window and temporal smoothing). A changing environment
//                      (updateEnvironment) also has its prefiltered cube rebuilt on the GPU
//                      (envmap::GpuPrefilter).
//   ambient occlusion  the object's per-vertex AO (ao module, GPU or CPU), when the mesh moved, and the
//                      ground's, ray traced against it; the object's interreflection, its light onto the
//                      ground, and what the object's shadow takes from the ground's light onto it.
//   shadow maps        one orthographic depth map per shadowed light (the brightest kMaxShadowedLights of
//                      the lights extracted from the probe), fitted to the object; object and ground cast.
//   background         the environment through the camera, or a background plate texel for pixel.
//   object and ground  albedo / pi * E(n) * AO + split-sum GGX specular from the prefiltered cube, with
//                      specular occlusion, plus each light extracted from the probe (Shading.h) times its
//                      percentage-closer soft shadow (Fernando 2005: a blocker search, then a filter whose
//                      radius is the penumbra of a cap of the light's half-angle s at the blocker distance,
//                      (d_receiver - d_blocker) tan s, with per-tap receiver-plane depths; docs/lights.md);
//                      the ground drawn alike or, as a shadow catcher, multiplying what is behind it.
//   msaa resolve       into the RGBA16F frame (readHdr).
//   post chain         exposure, bloom, glare and the tone curve (post::GpuPost), when set.
// The parts are internal classes (src/): IblEnvironment, ObjectMesh, GroundReceiver, ShadowMaps, Plate,
// FrameTargets, and one typed class per GPU program (Programs.h). What tests read back is in
// render/Inspection.h.
// Requires a current GL 4.5 context (gpu::HeadlessContext).

#include <glm/mat4x4.hpp>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "arlight/ao/Occlusion.h"
#include "arlight/core/Image.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/envmap/Prefilter.h"
#include "arlight/io/Mesh.h"
#include "arlight/post/Post.h"
#include "arlight/render/Camera.h"
#include "arlight/sh/Basis.h"
#include "arlight/sh/Lights.h"

namespace arlight::render {

/// How the GPU projects the environment onto SH.
enum class ShMethod { Exact, Uniform };

/// Environment-dependent settings.
struct EnvironmentSettings {
    float rotation = 0.0f;   ///< radians about +Y
    float intensity = 1.0f;  ///< radiance scale
    int specularSize = 128, specularLevels = 6, specularSamples = 128;
    sh::LightOptions lights;  ///< lights extracted from the probe (sh/Lights.h; maxLights 0: none)
};

/// A material that replaces the mesh's own, for every primitive.
struct MaterialOverride {
    glm::vec3 baseColor{0.8f};
    float metallic = 0.0f, roughness = 0.5f, reflectance = 0.5f;
    bool operator==(const MaterialOverride&) const = default;
};

/// Where ambient occlusion is computed: the GPU (ao::GpuOcclusion), the CPU reference (ao::Occlusion,
/// threaded), or Auto: the GPU, unless the GL renderer is a software rasteriser (llvmpipe, softpipe,
/// SwiftShader), where the CPU code runs several times faster on the same cores.
enum class AoDevice { Auto, Gpu, Cpu };

/// How a composite frame is anti-aliased. Msaa: the resize's sample count. Fxaa: one sample a pixel and
/// FXAA in the display pass (its 8-bit picture; readHdr is not filtered); over a plate only where the
/// renderer drew (the frame's alpha, at a pixel or a diagonal neighbour), so that the photograph passes as
/// it is. Auto: Fxaa on a software rasteriser (llvmpipe, where MSAA multiplies the cost of every draw),
/// MSAA elsewhere; the layers for a compositor (drawLayers) keep MSAA unless Fxaa is asked (their coverage
/// is the composite's edge).
enum class Antialiasing { Auto, Msaa, Fxaa };

/// How the object's occlusion and interreflection are computed. Rays (On): kObjectRays rays a surfel against
/// its triangles, counted per region of the sky and weighed by the residual environment's light (a surfel
/// loses more where it hides a brighter part of the sky, as GroundPlane::environmentShadow does for the
/// ground), and each bounce gathered where the same rays meet the object's front faces (ao::bounceFromHits).
/// They are cast again whenever the surfels change; a new sky or radiosity casts none. Off: Bunnell's
/// surfels (`settings`, on `device`), which follow a deforming mesh every frame for less. Auto: the rays,
/// until the mesh deforms (Renderer::updateMeshVertices), then the surfels, until a new mesh is set.
/// docs/interreflection.md gives both against Cycles.
enum class AoRays { Auto, On, Off };

/// Ambient occlusion of the object.
struct AoOptions {
    bool enabled = true;
    AoDevice device = AoDevice::Auto;
    ao::Settings settings;
    /// Bounces of diffuse light between the object's own surfaces (ao/Interreflection.h): 0 (off), 1 or 2.
    /// Computed with the AO (and again when the environment changes); needs the AO on. Two by default: the
    /// second brings every Cycles scene closer (docs/interreflection.md) for 1 to 2% of a moving frame.
    int interreflection = 2;
    /// Whether the occlusion and the interreflection are ray traced against the object's own triangles
    /// (Embree, on the CPU; ao/RayTraced.h) instead of carried by the surfels (AoRays).
    AoRays rays = AoRays::Auto;
    bool operator==(const AoOptions&) const = default;
};

/// Rays a surfel of the object when its occlusion is ray traced (AoRays).
inline constexpr int kObjectRays = 256;

/// At most this many lights cast shadows (shading.glsl MAX_SHADOWS).
inline constexpr int kMaxShadowedLights = 4;

/// Shadows of the lights extracted from the probe.
struct ShadowSettings {
    int lights = kMaxShadowedLights;  ///< the brightest this many lights cast shadows (0 ..
                                      ///< kMaxShadowedLights; 0: none)
    int mapSize = 1024;               ///< shadow map side in texels (256 .. 8192)
    int blockerSamples = 16;          ///< PCSS blocker-search taps (1 .. 64)
    int filterSamples = 32;           ///< PCSS filter taps, each a bilinear depth comparison (1 .. 64)
};

/// Checks a ShadowSettings; throws Error naming the field.
void validate(const ShadowSettings& settings);

/// A receiver under the object: a horizontal square (normal +Y) at `height`, centred below the object,
/// receiving (and casting) the lights' shadows and the object's ambient occlusion (ray traced against the
/// object, 256 rays per vertex of a kGroundGrid^2 grid within 10 bounding radii of it, when AO is on). Either
/// drawn, shaded like the object with its own material, or, as a shadow catcher (AR), not drawn at all: what
/// is behind it (the plate) is multiplied by the share of diffuse light the object leaves it (differential
/// rendering, Debevec 1998: (E - taken) / E, per channel, with the ambient part times (1 - AO) and each
/// light's cap times (1 - visibility) taken), so that without the object the plate stays exactly as it was.
struct GroundPlane {
    float height = 0.0f;                                           ///< world Y, metres
    float size = 4.0f;                                             ///< side, metres
    MaterialOverride material{glm::vec3(0.5f), 0.0f, 1.0f, 0.0f};  ///< Lambertian grey by default
    bool catcher = false;  ///< a shadow catcher: darken what is behind instead of being drawn
    /// A proxy of the real surroundings (a table, a wall, steps), world coordinates, instead of the
    /// plane (height and size unused). Its ambient occlusion is computed at its vertices, so tessellate
    /// it where the object is near.
    std::optional<io::Mesh> proxy;
    /// The object's occlusion of the ground weighed by the light of each direction (the residual
    /// environment's SH: the object takes more where it hides a brighter sky), not uniform.
    bool environmentShadow = true;
    /// The ground lights the object as the object leaves it: the probe's ground lights the object from
    /// below as it is without the object, so what the object's shadow takes from the ground's light (and
    /// what its own light adds) is taken from the object's lower side, with the ground's albedo (a
    /// catcher's estimated from the probe: GroundReceiver::albedo).
    bool lightsObject = true;
};

/// Vertices per side of the ground's grid (its ambient occlusion is computed at them).
inline constexpr int kGroundGrid = 97;

/// The layers a compositor needs to redo the AR composite (Renderer::renderPasses), row 0 at the top.
struct ArPasses {
    ImageRGBA
        object;  ///< the object (and a drawn ground) over nothing: linear, premultiplied alpha (coverage)
    ImageRGBA shadow;    ///< the shadow catcher's ratio (1 where nothing is taken; multiply the plate by it)
    Image<float> depth;  ///< camera distance along the view axis, metres, of the object (1e10 where none)
};

/// The two layers of Renderer::drawLayers, left on the GPU for a compositor that works there
/// (capture::GpuPlateComposite): GL texture names (RGBA16F, row 0 at the bottom, GL's order) of the
/// renderer's context, valid until the next draw or resize.
struct LayerTextures {
    unsigned object = 0;  ///< as ArPasses::object
    unsigned shadow = 0;  ///< as ArPasses::shadow
    int width = 0, height = 0;
};

/// One pass's time.
struct PassTime {
    std::string name;  ///< the pass's name (Renderer's pass names: "sh projection", "shadow maps", ...)
    double ms = 0.0;
};

/// Time of each pass of the last frame (fenced by glFinish), when timing is on, in the order they ran.
struct PassTimings {
    std::vector<PassTime> passes;
    /// The time of the pass named `name` (0 when it has not run).
    double ms(const std::string& name) const {
        for (const PassTime& p : passes)
            if (p.name == name) return p.ms;
        return 0.0;
    }
};

/// One pass of the frame: its name (the timing's) and the resources it reads and writes.
struct PassInfo {
    std::string name;
    std::vector<std::string> reads, writes;
};

class Renderer {
  public:
    /// Compiles the programs and builds the DFG table; a GL 4.5 context must be current.
    Renderer();
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// Sets the frame size and MSAA sample count (1, 2, 4, 8); throws Error on a bad size.
    void resize(int width, int height, int samples);
    /// How composite frames are anti-aliased (default Auto; the log says once what Auto chose).
    void setAntialiasing(Antialiasing mode);
    /// Uploads an environment (any projection; converted to lat-long on the GPU side) and builds its
    /// prefiltered specular cube on the CPU.
    void setEnvironment(const envmap::EnvMap& env, const EnvironmentSettings& settings);
    /// A new frame of a changing environment (a probe sequence, a video of a mirror ball, live input),
    /// with setEnvironment's settings: uploaded, and the prefiltered cube rebuilt on the GPU (compute;
    /// the CPU reference is envmap::prefilterGgx) without reading anything back. Lights are re-extracted
    /// on the CPU when the settings ask for them (settings.lights.maxLights > 0; set 0 for the cheapest
    /// update). prefiltered() is empty afterwards: readPrefiltered() reads the GPU cube. Throws Error
    /// before any setEnvironment.
    void updateEnvironment(const envmap::EnvMap& env);
    /// Changes only the environment's radiance scale (EnvironmentSettings::intensity; > 0, finite): a
    /// uniform, nothing rebuilt. Throws Error on a bad value.
    void setEnvironmentIntensity(float intensity);
    /// Changes only the environment's rotation about +Y (EnvironmentSettings::rotation, radians): the
    /// shading turns the probe by a uniform, and the lights' shadow maps are redrawn at the next frame.
    void setEnvironmentRotation(float radians);
    /// Temporal smoothing of the SH coefficients across projectSh(dt) calls: each projection moves the
    /// coefficients toward the new ones by 1 - exp(-dt / timeConstant) (a first-order low-pass: after a
    /// step change, 63% of the way in one time constant). 0 (the default): none. Throws Error if negative.
    void setShSmoothing(float timeConstant);
    /// Uploads a mesh and its materials, placed by `model` (object -> world).
    void setMesh(const io::Mesh& mesh, const glm::mat4& model);
    /// Moves the mesh's vertices (same count and triangles as setMesh's: a deforming mesh), object space;
    /// the ambient occlusion follows at the next computeAo(). Throws Error on a count mismatch.
    void updateMeshVertices(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals);
    /// Sets the ambient occlusion options (validated; throws Error).
    void setAmbientOcclusion(const AoOptions& options);
    /// Recomputes the per-vertex ambient occlusion if the mesh or the options changed (step 2b).
    void computeAo();
    /// Sets the post chain (post::GpuPost: exposure, bloom, glare, tone curve) run by applyPost(), or
    /// none (nullopt, the default): the display is then the HDR frame times 2^exposure, clamped.
    void setPost(std::optional<post::PostSettings> settings, float brightenHalfLife = 0.6f,
                 float darkenHalfLife = 0.25f);
    /// Runs the post chain on the resolved frame (step 4); dt = seconds since the previous frame for eye
    /// adaptation (negative: none, the frame's own exposure). Nothing without post settings.
    void applyPost(float dt = -1.0f);
    /// Sets the shadow settings (validated; throws Error). Shadows are on by default.
    void setShadows(const ShadowSettings& settings);
    /// Sets the ground receiver, or none (nullopt, the default).
    void setGround(std::optional<GroundPlane> ground);
    /// The ground's GroundPlane::environmentShadow: its occlusion weighed by the sky or uniform (no rays
    /// are cast again: the counts are weighed anew). Nothing without a ground.
    void setGroundEnvironmentShadow(bool on);
    /// The ground's GroundPlane::lightsObject. Nothing without a ground.
    void setGroundLightsObject(bool on);
    /// A background plate (a photograph, linear RGBA, row 0 at the top) drawn instead of the environment,
    /// texel for pixel, or none (nullopt). The frame must then be the plate's size (drawFrame throws
    /// otherwise). With a catcher ground, the frame is the AR composite.
    void setPlate(std::optional<ImageRGBA> plate);
    /// setPlate by reference: a plate of the same size as the last one reuses its texture (video frames).
    void setPlate(const ImageRGBA& plate);
    /// Replaces every material (or restores the mesh's own with nullopt).
    void setMaterialOverride(std::optional<MaterialOverride> m);
    /// Chooses the SH projection run by projectSh(); `windowFactors` scale bands 0, 1, 2.
    void setShProjection(ShMethod method, int uniformN, glm::vec3 windowFactors = glm::vec3(1.0f));

    /// Runs the GPU SH projection (step 1); dt = seconds since the previous projection, for the temporal
    /// smoothing (negative: none, the coefficients are replaced). Only what changed: nothing while the
    /// coefficients already hold the projection of the environment, the projection's settings and the
    /// ground's light (a still probe costs nothing after its first frame, or after its smoothing settled).
    void projectSh(float dt = -1.0f);
    /// Whether projectSh projects every time, changed or not (the paper's system, and what `arlight bench
    /// ibl` and `bench frame` time). Off by default.
    void setShEveryFrame(bool on);
    /// Draws background and object into the HDR target and resolves it (steps 2, 3).
    void drawFrame(const Camera& camera);
    /// The compositor's layers of the frame drawFrame(camera) would draw, without the composite: the
    /// object layer, then the shadow layer on the object layer's depth (the object is drawn once), and the
    /// depth when asked. What the AR output composites over the plate itself (capture/PlateLook.h). The
    /// resolved frame holds the shadow layer afterwards.
    ArPasses renderLayers(const Camera& camera, bool depth);
    /// The layers of renderLayers drawn and left on the GPU (layerTextures()), nothing read back.
    void drawLayers(const Camera& camera);
    /// The layers of the last drawLayers or renderLayers.
    LayerTextures layerTextures() const;
    /// renderLayers(camera, true), then the composite drawn again (the resolved frame holds it afterwards).
    ArPasses renderPasses(const Camera& camera);
    /// projectSh(dt), computeAo(), drawFrame(), then applyPost(dt).
    void render(const Camera& camera, float dt = -1.0f);

    /// The resolved linear HDR frame (RGBA, row 0 at the top). Over a plate, alpha is the coverage of what
    /// the renderer drew (0 where the plate shows, through the catcher's shadow too); readDisplay's alpha is
    /// 1 there.
    ImageRGBA readHdr() const;
    /// The display frame as 8-bit sRGB RGBA bytes: the post chain's result when post is set (exposureEv
    /// unused: the post settings hold the exposure), else HDR * 2^exposureEv, clamped.
    std::vector<unsigned char> readDisplay(float exposureEv);
    /// Draws the display image (as readDisplay encodes it) into `framebuffer` (0: the window), scaled to
    /// the rectangle (x, y, width, height) in GL's window coordinates (origin at the bottom left).
    void presentTo(unsigned framebuffer, int x, int y, int width, int height, float exposureEv);

    /// Turns per-pass timing on or off (off by default): each pass is fenced by glFinish and timed on the
    /// wall clock, which serialises CPU and GPU.
    void setTiming(bool on);
    /// Per-pass times of the last projectSh() / drawFrame() with timing on (wall clock, fenced).
    PassTimings lastTimings() const;
    /// The same passes' GL timer queries (GPU time on a GPU; next to nothing on llvmpipe).
    PassTimings lastGpuTimings() const;

    /// The lights extracted from the environment (environment axes; at most 8 reach the shader).
    const std::vector<sh::Light>& lights() const;
    /// The frame's passes in the order they run, with what each reads and writes.
    std::vector<PassInfo> framePasses() const;
    /// Frame width in pixels.
    int width() const;
    /// Frame height in pixels.
    int height() const;

  private:
    friend class RendererInspection;
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace arlight::render
