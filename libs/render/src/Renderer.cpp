// The renderer: its parts (Environment.h, ObjectMesh.h, GroundReceiver.h, ShadowMaps.h, FrameTargets.h,
// Programs.h) and the frame as a list of named passes over them.
#include "arlight/render/Renderer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <glm/gtc/matrix_inverse.hpp>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "Environment.h"
#include "FrameTargets.h"
#include "GlUpload.h"
#include "GroundReceiver.h"
#include "ObjectMesh.h"
#include "PassTimer.h"
#include "Plate.h"
#include "Programs.h"
#include "ShaderInterface.h"
#include "ShadowMaps.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/core/Math.h"
#include "arlight/gpu/Context.h"
#include "arlight/post/GpuPost.h"
#include "arlight/render/Inspection.h"

namespace arlight::render {

namespace {

// What the passes of one frame share.
struct FrameContext {
    glm::vec3 cameraPosition{0.0f};
    glm::mat4 viewProj{1.0f};
    glm::mat3 toEnv{1.0f};
    float dt = -1.0f;
};

// Sets `value` for the scope, then puts back what it was (also when the scope throws).
template <class T>
class ScopedValue {
  public:
    ScopedValue(T& value, T during) : mValue(value), mBefore(value) { mValue = during; }
    ~ScopedValue() { mValue = mBefore; }
    ScopedValue(const ScopedValue&) = delete;
    ScopedValue& operator=(const ScopedValue&) = delete;

  private:
    T& mValue;
    T mBefore;
};

// One pass: PassInfo and what it does.
struct FramePass {
    PassInfo info;
    std::function<void(const FrameContext&)> run;
};

}  // namespace

struct Renderer::Impl {
    gpu::ShaderLibrary shaders = rendererShaders();
    BackgroundProgram background{shaders, false}, backgroundPlate{shaders, true};
    MeshProgram catcher{shaders, MeshVariant::Catcher};
    // A flat ground in a still scene: its lights' visibility read from ShadowMaps::bakeGround's texture.
    MeshProgram groundBaked{shaders, MeshVariant::Shaded, VisibilitySource::BakedGround, false},
        catcherBaked{shaders, MeshVariant::Catcher, VisibilitySource::BakedGround};
    // The shaded programs of the object and a drawn ground, by where the lights' visibility comes from and
    // whether they read material textures, each built on first use.
    std::map<std::pair<VisibilitySource, bool>, MeshProgram> meshPrograms;
    const MeshProgram& meshProgram(VisibilitySource visibility, bool textured);
    DisplayProgram display{shaders, false}, displayFxaa{shaders, true},
        displayFxaaMasked{shaders, true, true};
    // FXAA's taps between texels (display.frag).
    gpu::Sampler linearClamp = gpu::createSampler(GL_LINEAR, GL_CLAMP_TO_EDGE);
    IblEnvironment environment;
    ObjectMesh object;
    GroundReceiver ground;
    ShadowMaps shadows{shaders};
    FrameTargets targets;
    gpu::VertexArray emptyVao = gpu::createVertexArray();
    Plate plate;
    gpu::Texture dfgTex, whiteTex;
    Image<glm::vec2> dfgTable;
    std::optional<MaterialOverride> override_;
    std::optional<post::PostSettings> postSettings;
    std::unique_ptr<post::GpuPost> gpuPost;
    bool postDone = false;
    PassTimer timer;
    // What drawFrame draws: the composite, or one of renderPasses' layers.
    enum class Layer { Composite, Object, Shadow };
    Layer layer = Layer::Composite;
    // The shadow layer drawn on the object layer's depth (renderLayers), into the one-sample target: the
    // object is not drawn again.
    bool onObjectDepth = false;
    // Frames drawn (the composite, or a set of layers; renderPasses' composite after its layers is the same
    // frame): the shadow maps bake the ground's visibility on the first frame after the one that drew them.
    std::uint64_t frame = 0;
    bool sameFrame = false;
    // The background depends on the camera, the environment and the plate alone (a plate on none but
    // itself): a frame whose inputs are the last frame's copies it back (one blit instead of the full-screen
    // pass). The copy is taken on the second frame in a row with the same inputs, so a moving camera pays
    // nothing for it. backgroundVersion counts the changes of the environment and the plate.
    struct BackgroundInputs {
        glm::mat4 viewProj;
        glm::mat3 toEnv;
        glm::vec3 camera;
        std::uint64_t version;
        int width, height, samples;
        bool operator==(const BackgroundInputs&) const = default;
    };
    std::uint64_t backgroundVersion = 0;
    std::optional<BackgroundInputs> lastBackground, keptBackground;
    // The object's lights' visibility kept on screen. At one sample a pixel, each pixel's lookups depend on
    // the view and the shadow maps alone (shadow.glsl turns its taps by the pixel), so a frame whose view
    // and maps are the last frame's reads them, one fetch instead of the PCSS taps
    // (VisibilitySource::KeptOnScreen). They are written (MapsKeptOnScreen) on the second frame in a row
    // with the same view, so a moving camera pays nothing for them. The composite only, and not with
    // see-through primitives (blended over what they cover, they would leave their own visibility there).
    struct ScreenVisibilityView {
        glm::mat4 viewProj, model;
        std::uint64_t maps, targets;  // ShadowMaps::version, FrameTargets::generation
        bool operator==(const ScreenVisibilityView&) const = default;
    };
    std::optional<ScreenVisibilityView> lastView, keptVisibility;
    bool visibilityRead = false, visibilityWritten = false;  // whether the last frame's object read, wrote it
    // The object's program for this frame, with the lookups, the lookups kept (its framebuffer bound), or
    // the kept ones read (bound).
    const MeshProgram& objectProgram(const FrameContext& ctx);
    // Whether the targets hold the layers of drawLayers (until the next draw or resize).
    bool layersDrawn = false;
    // Anti-aliasing: the mode, the sample count asked for, whether this frame has FXAA, and whether the
    // log has said what Auto chose.
    Antialiasing antialiasing = Antialiasing::Auto;
    const bool software = gpu::softwareRenderer();  // (the renderer's context does not change)
    int samples = 4;
    bool fxaa = false, saidFxaa = false;
    // Whether this frame gets one sample a pixel and FXAA; reallocates the targets when that changes.
    void chooseAntialiasing();
    // Whether the ground's occlusion needs weighing by the sky again (a new probe, rotation or ground).
    bool skyChanged = true;
    // Whether the object's interreflection needs computing again (new AO, probe, rotation or material).
    bool bounceChanged = true;
    std::vector<FramePass> passes;

    Impl();
    // Runs the passes from `first` to `last` (by name) in order, each timed.
    void run(const std::string& first, const std::string& last, const FrameContext& ctx);
    void computeAo();
    // The ground below the object's horizon in its light (GroundPlane::lightsObject), or the probe's own.
    void placeGround();
    void drawBackground(const FrameContext& ctx);
    void drawObjectAndGround(const FrameContext& ctx);
    void setFrameUniforms(const MeshProgram& p, const FrameContext& ctx) const;
    void setMaterial(const MeshProgram& p, const GpuMaterial& mat) const;
    void drawObject(const MeshProgram& p, const glm::vec3& cameraPosition) const;
    void drawGround(const MeshProgram& p, const FrameContext& ctx) const;
    void encodeDisplay(float exposureEv);
    // The last frame's camera (world -> clip), for the display pass's FXAA rectangle.
    glm::mat4 frameViewProj{1.0f};
    // The pixels (GL window coordinates: x, y, width, height) that can hold what the renderer drew over the
    // background (the environment or a plate): the object's bounding sphere on screen and 2 pixels around
    // it (FXAA changes no pixel farther from its edges); the whole frame with a drawn ground, or when the
    // sphere reaches behind the camera; none without an object.
    std::optional<glm::ivec4> drawnOverBackground() const;
    // The object layer (kept, with its depth when asked), then the shadow layer on its depth.
    void drawLayers(Renderer& self, const Camera& camera, Image<float>* depth);
};

Renderer::Impl::Impl() {
    const auto pass = [&](std::string name, std::vector<std::string> reads, std::vector<std::string> writes,
                          std::function<void(const FrameContext&)> run) {
        passes.push_back({{std::move(name), std::move(reads), std::move(writes)}, std::move(run)});
    };
    pass("sh projection", {"residual environment", "ground"}, {"sh coefficients", "lights"},
         [this](const FrameContext& c) {
             placeGround();
             environment.project(c.dt);
         });
    pass("ambient occlusion", {"object mesh", "ground", "sh coefficients", "lights"},
         {"object ao", "object bounce", "ground ao"}, [this](const FrameContext&) { computeAo(); });
    pass("shadow maps", {"lights", "object mesh", "ground"}, {"shadow maps"}, [this](const FrameContext& c) {
        shadows.render(object, ground, environment.lights(), c.toEnv, !override_, frame);
        shadows.bakeGround(ground, object.centre(), frame);
    });
    pass("background", {"environment", "plate"}, {"hdr msaa"},
         [this](const FrameContext& c) { drawBackground(c); });
    pass("object and ground",
         {"sh coefficients", "prefiltered cube", "dfg table", "lights", "shadow maps", "object mesh",
          "object ao", "object bounce", "ground", "ground ao", "hdr msaa"},
         {"hdr msaa", "depth"}, [this](const FrameContext& c) { drawObjectAndGround(c); });
    pass("msaa resolve", {"hdr msaa"}, {"hdr"}, [this](const FrameContext&) { targets.resolve(); });
    pass("post chain", {"hdr"}, {"display linear"}, [this](const FrameContext& c) {
        // The resolved frame is bottom-up: the glare's vertical direction is flipped to match the picture.
        gpuPost->process(targets.resolved(), targets.width(), targets.height(), *postSettings, c.dt, true);
        postDone = true;
    });

    // Split-sum DFG table (CPU, once).
    dfgTable = envmap::dfgTable(64, 512);
    dfgTex = gpu::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(dfgTex.id(), 1, GL_RG32F, 64, 64);
    glTextureSubImage2D(dfgTex.id(), 0, 0, 0, 64, 64, GL_RG, GL_FLOAT, dfgTable.data());
    glTextureParameteri(dfgTex.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(dfgTex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(dfgTex.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(dfgTex.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    whiteTex = uploadTexture2D(ImageRGBA(1, 1, glm::vec4(1.0f)), false);
    gpu::checkGlError("Renderer setup");
}

void Renderer::Impl::run(const std::string& first, const std::string& last, const FrameContext& ctx) {
    bool on = false;
    for (const FramePass& p : passes) {
        on = on || p.info.name == first;
        if (!on) continue;
        timer.begin(p.info.name);
        p.run(ctx);
        timer.end(p.info.name);
        if (p.info.name == last) return;
    }
}

void Renderer::Impl::computeAo() {
    if (object.aoDirty()) {
        object.computeAo();
        ground.invalidateAo();
        bounceChanged = true;
    }
    // The environment's light, read back from the GPU once, by the first step that needs it.
    std::optional<SkyLight> sky;
    const auto skyLight = [&]() -> const SkyLight& {
        if (!sky) sky = environment.skyLight();
        return *sky;
    };
    if (bounceChanged && object.present() && environment.ready()) {
        bounceChanged = false;
        const SkyLight& light = skyLight();
        std::optional<glm::vec3> albedo;
        if (override_) albedo = override_->baseColor * (1.0f - override_->metallic);
        object.setSky(&environment.residual(), environment.toEnv());
        object.computeBounce(light, albedo);
        ground.invalidateBounce();
    }
    if (skyChanged && ground.present() && environment.ready()) {
        skyChanged = false;
        ground.setSky(ground.plane().environmentShadow ? &environment.residual() : nullptr,
                      environment.toEnv());
    }
    // The wide shadowed lights the ground ray traces (also when the lights or the object's size changed).
    if (ground.present() && environment.ready()) {
        const std::vector<sh::Light>& lights = environment.lights();
        std::vector<std::vector<glm::vec3>> traced(
            static_cast<std::size_t>(shadows.count(lights.size(), object)));
        const glm::mat3 toWorld = glm::transpose(environment.toEnv());
        for (std::size_t i = 0; i < traced.size(); ++i)
            if (ground.tracesLight(lights[i].halfAngle(), object.radius()))
                traced[i] = GroundReceiver::lightDirections(lights[i], toWorld);
        ground.setTracedLights(std::move(traced));
    }
    // (Also a ground set after the object's AO.)
    ground.computeAo(object.aoOptions().enabled ? object.surfels() : nullptr, object.centre(),
                     object.radius());
    // The object's light onto the ground, from its radiosity (with the interreflection).
    if (ground.present() && ground.bounceDirty()) {
        const bool lit = object.hasBounce() && object.aoOptions().enabled;
        ground.computeBounce(lit ? object.surfels() : nullptr,
                             lit ? object.surfelRadiosity() : std::vector<glm::vec3>{});
        // The ground's light onto the object, as the object leaves the ground (with its AO on).
        const std::vector<float> acc = object.surfelAccessibility();
        if (!acc.empty() && environment.ready())
            object.setGroundLight(ground.lightOnObject(*object.surfels(), object.bounceTree(), acc,
                                                       skyLight(), object.centre(), object.radius()));
        else
            object.setGroundLight({});
        // One more round of the light between them: the object's light onto the ground gathered again with
        // what the ground changes of the object's (its lower side in its own shadow on the ground sends the
        // ground less). Along the same rays, none cast.
        if (lit && !acc.empty() && environment.ready()) {
            ground.invalidateBounce();
            ground.computeBounce(object.surfels(), object.surfelRadiosity(true));
        }
    }
}

void Renderer::Impl::placeGround() {
    std::optional<glm::vec3> radiance;
    if (ground.present() && ground.plane().lightsObject && environment.ready()) {
        const glm::vec3 above = environment.above();
        radiance = ground.albedo(above, environment.below()) * above / PI_F;
    }
    if (!environment.setGroundRadiance(radiance)) return;
    shadows.invalidate();  // (the lights below the horizon leave or come back)
    bounceChanged = true;
}

void Renderer::Impl::drawBackground(const FrameContext& ctx) {
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    const int w = targets.width(), h = targets.height();
    if (plate.present() && (plate.width() != w || plate.height() != h))
        throw Error("Renderer: the frame is " + std::to_string(w) + "x" + std::to_string(h) +
                    " but the background plate is " + std::to_string(plate.width()) + "x" +
                    std::to_string(plate.height()));
    if (layer != Layer::Composite) return;
    // A plate is drawn texel for pixel: the camera does not change it (a tracked camera over a still plate
    // keeps the copy).
    const bool seen = !plate.present();
    const BackgroundInputs inputs{seen ? ctx.viewProj : glm::mat4(1.0f),
                                  seen ? ctx.toEnv : glm::mat3(1.0f),
                                  seen ? ctx.cameraPosition : glm::vec3(0.0f),
                                  backgroundVersion,
                                  w,
                                  h,
                                  targets.samples()};
    if (keptBackground == inputs && targets.restoreBackground()) return;
    const BackgroundProgram& bg = plate.present() ? backgroundPlate : background;
    glUseProgram(bg.program.id());
    bg.invViewProj.set(glm::inverse(ctx.viewProj));
    bg.toEnv.set(ctx.toEnv);
    bg.cameraPos.set(ctx.cameraPosition);
    bg.intensity.set(environment.settings().intensity);
    glBindTextureUnit(shader::UNIT_ENV, environment.envTexture());
    glBindTextureUnit(shader::UNIT_PLATE, plate.texture());
    glBindVertexArray(emptyVao.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    if (lastBackground == inputs) {
        targets.keepBackground();
        keptBackground = inputs;
    }
    lastBackground = inputs;
}

// The frame's uniforms, for the mesh program and the shadow catcher's.
void Renderer::Impl::setFrameUniforms(const MeshProgram& p, const FrameContext& ctx) const {
    p.viewProj.set(ctx.viewProj);
    p.cameraPos.set(ctx.cameraPosition);
    p.maxLod.set(static_cast<float>(environment.prefilter().levels() - 1));
    p.toEnv.set(ctx.toEnv);
    p.intensity.set(environment.settings().intensity);
    const std::vector<sh::Light>& lights = environment.lights();
    const int lightCount = static_cast<int>(std::min<std::size_t>(lights.size(), shader::MAX_LIGHTS));
    p.lightCount.set(lightCount);
    p.tracedLights.set(glm::vec4(0.0f));  // (the ground's, set by drawGround)
    p.shBand4.set(std::span<const glm::vec3>(environment.band4().c));
    if (lightCount > 0) {
        std::vector<glm::vec4> dirs;
        std::vector<glm::vec3> powers;
        for (int i = 0; i < lightCount; ++i) {
            const sh::Light& l = lights[static_cast<std::size_t>(i)];
            dirs.emplace_back(l.direction, static_cast<float>(l.solidAngle));
            powers.emplace_back(l.power);
        }
        p.lightDir.set(std::span<const glm::vec4>(dirs));
        p.lightPower.set(std::span<const glm::vec3>(powers));
    }
    shadows.bind(p.shadow);
}

void setCapability(GLenum capability, bool on) {
    if (on)
        glEnable(capability);
    else
        glDisable(capability);
}

// One primitive's material: its own, or (an override) the override's factors with no textures.
void Renderer::Impl::setMaterial(const MeshProgram& p, const GpuMaterial& mat) const {
    p.baseColor.set(override_ ? glm::vec4(override_->baseColor, 1.0f) : mat.baseColor);
    p.metallic.set(override_ ? override_->metallic : mat.metallic);
    p.roughness.set(override_ ? override_->roughness : mat.roughness);
    p.reflectance.set(override_ ? override_->reflectance : mat.reflectance);
    p.emissive.set(override_ ? glm::vec3(0.0f) : mat.emissive);  // an override replaces emission too
    p.specularColor.set(override_ ? glm::vec3(1.0f) : mat.specularColor);
    p.occlusionStrength.set(mat.occlusionStrength);
    p.normalScale.set(mat.normalScale);
    bindMaterial(p.material, mat, !override_);
}

// The object's primitives: opaque and cut-out ones first, then see-through (BLEND) ones sorted back to
// front by the distance of their centres from the camera, blended over what is drawn, without writing
// depth (glTF's order is not a depth order; within a primitive, triangles keep the file's order). One-sided
// materials (glTF's default) cull their back faces; the loader keeps faces counter-clockwise under mirroring
// transforms.
void Renderer::Impl::drawObject(const MeshProgram& p, const glm::vec3& cameraPosition) const {
    p.model.set(object.model());
    p.normalMatrix.set(glm::mat3(glm::inverseTranspose(glm::mat3(object.model()))));
    glBindVertexArray(object.vertexArray());
    glVertexAttrib1f(3, 1.0f);              // the accessibility when AO is off (attribute 3 disabled)
    glVertexAttrib3f(7, 0.0f, 0.0f, 0.0f);  // no interreflection (attribute 7 disabled)
    glVertexAttrib3f(8, 0.0f, 0.0f, 0.0f);  // no ground light (attribute 8 disabled)
    if (layer == Layer::Shadow)
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);  // the object only hides the ground
    std::vector<std::pair<float, const io::Primitive*>> blended;
    for (const io::Primitive& prim : object.primitives()) {
        const GpuMaterial& mat = object.material(prim);
        if (!override_ && mat.alphaMode == io::AlphaMode::Blend) {
            const glm::vec3 c = glm::vec3(object.model() * glm::vec4(object.primitiveCentre(prim), 1.0f));
            blended.emplace_back(glm::length(c - cameraPosition), &prim);
            continue;
        }
        setMaterial(p, mat);
        setCapability(GL_CULL_FACE, !mat.doubleSided);
        ObjectMesh::drawPrimitive(prim);
    }
    std::sort(blended.begin(), blended.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    if (!blended.empty() && layer != Layer::Shadow) {
        glEnable(GL_BLEND);
        // Over: colour by alpha; the alpha channel (object.exr's coverage) accumulates 1 - prod(1 - a).
        glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
        glDepthMask(GL_FALSE);
        // A double-sided one draws its back faces first, then its front faces (Filament's two passes), so
        // that the near side is blended over the far side.
        glEnable(GL_CULL_FACE);
        for (const auto& [distance, prim] : blended) {
            const GpuMaterial& mat = object.material(*prim);
            setMaterial(p, mat);
            if (mat.doubleSided) {
                glCullFace(GL_FRONT);
                ObjectMesh::drawPrimitive(*prim);
            }
            glCullFace(GL_BACK);
            ObjectMesh::drawPrimitive(*prim);
        }
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
    }
    glDisable(GL_CULL_FACE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

// The ground: drawn with the object's program, or (CATCHER) the shadow ratio multiplying what is behind.
void Renderer::Impl::drawGround(const MeshProgram& p, const FrameContext& ctx) const {
    const GroundPlane& g = ground.plane();
    const bool baked = shadows.groundBaked();
    const MeshProgram& q = g.catcher ? (baked ? catcherBaked : catcher) : (baked ? groundBaked : p);
    if (&q != &p) {
        glUseProgram(q.program.id());
        setFrameUniforms(q, ctx);
    }
    if (baked) shadows.bindGround(q);
    q.model.set(ground.model(object.centre()));
    q.normalMatrix.set(glm::mat3(1.0f));
    q.baseColor.set(glm::vec4(g.material.baseColor, 1.0f));
    q.metallic.set(g.material.metallic);
    q.roughness.set(g.material.roughness);
    q.reflectance.set(g.material.reflectance);
    q.emissive.set(glm::vec3(0.0f));
    q.specularColor.set(glm::vec3(1.0f));
    bindMaterial(q.material, GpuMaterial{}, false);
    glVertexAttrib3f(7, 0.0f, 0.0f, 0.0f);  // no light from the object (attribute 7 disabled)
    q.tracedLights.set(ground.tracedLights());
    if (g.catcher) {
        // What is behind (the plate) times the share of light the object leaves the ground; the object,
        // drawn first, hides the ground by depth.
        glDepthMask(GL_FALSE);
        glEnable(GL_BLEND);
        glBlendFunc(GL_DST_COLOR, GL_ZERO);
    }
    ground.draw();
    if (g.catcher) {
        glDisable(GL_BLEND);
        glDepthMask(GL_TRUE);
    }
}

const MeshProgram& Renderer::Impl::meshProgram(VisibilitySource visibility, bool textured) {
    const auto key = std::make_pair(visibility, textured);
    auto it = meshPrograms.find(key);
    if (it == meshPrograms.end())
        it = meshPrograms.try_emplace(key, shaders, MeshVariant::Shaded, visibility, textured).first;
    return it->second;
}

const MeshProgram& Renderer::Impl::objectProgram(const FrameContext& ctx) {
    visibilityRead = visibilityWritten = false;
    const bool textured = !override_ && object.textured();
    const auto& prims = object.primitives();
    const bool blended = !override_ && std::any_of(prims.begin(), prims.end(), [&](const io::Primitive& p) {
        return object.material(p).alphaMode == io::AlphaMode::Blend;
    });
    if (layer != Layer::Composite || onObjectDepth || targets.samples() != 1 || shadows.mapCount() == 0 ||
        blended)
        return meshProgram(VisibilitySource::Maps, textured);
    const ScreenVisibilityView view{ctx.viewProj, object.model(), shadows.version(), targets.generation()};
    const bool read = keptVisibility == view, keep = !read && lastView == view;
    lastView = view;
    if (read) {
        glBindTextureUnit(shader::UNIT_SCREEN_VISIBILITY, targets.visibility());
        visibilityRead = true;
        return meshProgram(VisibilitySource::KeptOnScreen, textured);
    }
    if (!keep) return meshProgram(VisibilitySource::Maps, textured);
    glBindFramebuffer(GL_FRAMEBUFFER, targets.visibilityFramebuffer());
    keptVisibility = view;
    visibilityWritten = true;
    return meshProgram(VisibilitySource::MapsKeptOnScreen, textured);
}

void Renderer::Impl::drawObjectAndGround(const FrameContext& ctx) {
    if (!object.present()) return;
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glBindBufferBase(GL_UNIFORM_BUFFER, shader::UBO_COEFFS, environment.projection().coefficientBuffer());
    glBindTextureUnit(shader::UNIT_PREFILTERED, environment.prefilter().cube());
    glBindTextureUnit(shader::UNIT_DFG, dfgTex.id());
    const MeshProgram& p = objectProgram(ctx);
    glUseProgram(p.program.id());
    setFrameUniforms(p, ctx);
    if (!onObjectDepth) drawObject(p, ctx.cameraPosition);
    if (visibilityRead || visibilityWritten) {  // (the ground has its own visibility)
        glBindFramebuffer(GL_FRAMEBUFFER, targets.msaaFramebuffer());
        glBindTextureUnit(shader::UNIT_SCREEN_VISIBILITY, 0);
    }
    // The catcher belongs to the shadow layer and the composite; a drawn ground to the object layer too
    // (the ground has no textures).
    if (ground.present() && (ground.plane().catcher ? layer != Layer::Object : layer != Layer::Shadow)) {
        const MeshProgram& g = meshProgram(VisibilitySource::Maps, false);
        if (&g != &p) {
            glUseProgram(g.program.id());
            setFrameUniforms(g, ctx);
        }
        drawGround(g, ctx);
    }
    ShadowMaps::unbind();
}

std::optional<glm::ivec4> Renderer::Impl::drawnOverBackground() const {
    const int w = targets.width(), h = targets.height();
    const glm::ivec4 all(0, 0, w, h);
    if (ground.present() && !ground.plane().catcher) return all;
    if (!object.present()) return std::nullopt;
    glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (int k = 0; k < 8; ++k) {
        const glm::vec3 corner =
            object.centre() +
            object.radius() * glm::vec3(k & 1 ? 1.0f : -1.0f, k & 2 ? 1.0f : -1.0f, k & 4 ? 1.0f : -1.0f);
        const glm::vec4 clip = frameViewProj * glm::vec4(corner, 1.0f);
        if (!(clip.w > 1e-6f)) return all;
        const glm::vec2 px = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * glm::vec2(w, h);
        lo = glm::min(lo, px), hi = glm::max(hi, px);
    }
    const glm::ivec2 a = glm::clamp(glm::ivec2(glm::floor(lo)) - 2, glm::ivec2(0), glm::ivec2(w, h));
    const glm::ivec2 b = glm::clamp(glm::ivec2(glm::ceil(hi)) + 2, glm::ivec2(0), glm::ivec2(w, h));
    if (b.x <= a.x || b.y <= a.y) return std::nullopt;
    return glm::ivec4(a, b - a);
}

void Renderer::Impl::encodeDisplay(float exposureEv) {
    glBindFramebuffer(GL_FRAMEBUFFER, targets.displayFramebuffer());
    glViewport(0, 0, targets.width(), targets.height());
    glDisable(GL_DEPTH_TEST);
    const bool aa = fxaa && layer == Layer::Composite;
    // FXAA smooths the edges of what the renderer drew over the background. The background itself, the
    // environment or a plate, has no edges of the renderer's: MSAA leaves it as it is, and FXAA would only
    // soften its own detail (over a plate it is kept exact: MASKED). So the plain encode goes over the
    // frame, then FXAA within the rectangle that can hold those edges (a software rasteriser would pay
    // FXAA's taps at every pixel); the whole frame with a drawn ground.
    const std::optional<glm::ivec4> rect = aa ? drawnOverBackground() : std::nullopt;
    const bool whole = rect && rect->x == 0 && rect->y == 0 && rect->z == targets.width() &&
                       rect->w == targets.height() && !plate.present();
    const auto pass = [&](const DisplayProgram& p) {
        glUseProgram(p.program.id());
        p.alphaFloor.set(plate.present() ? 1.0f : 0.0f);  // (over a plate, alpha is the renderer's coverage)
        // The post chain's display-linear result, or the HDR frame times 2^exposure.
        p.exposureScale.set(postDone ? 1.0f : std::exp2(exposureEv));
        glBindTextureUnit(0, postDone ? gpuPost->resultTexture() : targets.resolved());
        glBindSampler(0, linearClamp.id());
        glBindVertexArray(emptyVao.id());
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glBindSampler(0, 0);
    };
    pass(whole ? displayFxaa : display);
    if (!rect || whole) return;
    glEnable(GL_SCISSOR_TEST);
    glScissor(rect->x, rect->y, rect->z, rect->w);
    pass(plate.present() ? displayFxaaMasked : displayFxaa);
    glDisable(GL_SCISSOR_TEST);
}

Renderer::Renderer() : mImpl(std::make_unique<Impl>()) {}

Renderer::~Renderer() = default;

void Renderer::resize(int width, int height, int samples) {
    mImpl->samples = samples;
    mImpl->targets.resize(width, height, mImpl->fxaa ? 1 : samples);
    mImpl->layersDrawn = false;
}

void Renderer::setAntialiasing(Antialiasing mode) {
    mImpl->antialiasing = mode;
}

void Renderer::Impl::chooseAntialiasing() {
    const bool on =
        antialiasing == Antialiasing::Fxaa ||
        (antialiasing == Antialiasing::Auto && layer == Layer::Composite && software && samples > 1);
    if (on && antialiasing == Antialiasing::Auto && !saidFxaa) {
        saidFxaa = true;
        log::info("anti-aliasing: FXAA at one sample a pixel instead of " + std::to_string(samples) +
                  "x MSAA on this software rasteriser (output.antialias auto; msaa keeps MSAA)");
    }
    fxaa = on;
    targets.resize(targets.width(), targets.height(), on ? 1 : samples);
}

void Renderer::setEnvironment(const envmap::EnvMap& env, const EnvironmentSettings& settings) {
    mImpl->environment.set(env, settings);
    ++mImpl->backgroundVersion;
    mImpl->shadows.invalidate();
    mImpl->skyChanged = true;
    mImpl->bounceChanged = true;
}

void Renderer::updateEnvironment(const envmap::EnvMap& env) {
    mImpl->environment.update(env);
    ++mImpl->backgroundVersion;
    mImpl->shadows.invalidate();
    mImpl->skyChanged = true;
    mImpl->bounceChanged = true;
}

void Renderer::setEnvironmentRotation(float radians) {
    if (!std::isfinite(radians)) throw Error("the environment's rotation must be finite");
    if (mImpl->environment.settings().rotation == radians) return;  // (the viewer sets it with every control)
    mImpl->environment.setRotation(radians);
    ++mImpl->backgroundVersion;
    mImpl->shadows.invalidate();  // the lights turn with the probe
    mImpl->skyChanged = true;
    mImpl->bounceChanged = true;
}

void Renderer::setEnvironmentIntensity(float intensity) {
    if (!(intensity > 0.0f) || !std::isfinite(intensity))
        throw Error("the environment's intensity must be a finite number > 0");
    mImpl->environment.setIntensity(intensity);
    ++mImpl->backgroundVersion;
}

void Renderer::setShSmoothing(float timeConstant) {
    if (!(timeConstant >= 0.0f) || !std::isfinite(timeConstant))
        throw Error("SH smoothing: the time constant must be a finite number of seconds >= 0");
    mImpl->environment.setSmoothing(timeConstant);
}

void Renderer::setShProjection(ShMethod method, int uniformN, glm::vec3 windowFactors) {
    mImpl->environment.setProjection(method, uniformN, windowFactors);
}

void Renderer::setMesh(const io::Mesh& mesh, const glm::mat4& model) {
    mImpl->object.set(mesh, model);
    mImpl->shadows.invalidate();
}

void Renderer::updateMeshVertices(std::span<const glm::vec3> positions, std::span<const glm::vec3> normals) {
    mImpl->object.updateVertices(positions, normals);
    mImpl->shadows.invalidate();
}

void Renderer::setAmbientOcclusion(const AoOptions& options) {
    mImpl->object.setAo(options);
}

void Renderer::setMaterialOverride(std::optional<MaterialOverride> o) {
    if (o == mImpl->override_) return;  // (the viewer sets it with every control)
    mImpl->override_ = o;
    // An override's materials are opaque: cut-outs cast whole shadows and occlude as a whole.
    mImpl->shadows.invalidate();
    mImpl->object.setOwnMaterials(!o);
    mImpl->bounceChanged = true;
}

void Renderer::setShadows(const ShadowSettings& settings) {
    mImpl->shadows.setSettings(settings);
}

void Renderer::setGround(std::optional<GroundPlane> ground) {
    if (!ground) mImpl->object.setGroundLight({});
    mImpl->ground.set(std::move(ground));
    mImpl->shadows.invalidate();
    mImpl->skyChanged = true;
}

void Renderer::setGroundEnvironmentShadow(bool on) {
    Impl& m = *mImpl;
    if (!m.ground.present() || m.ground.plane().environmentShadow == on) return;
    m.ground.setEnvironmentShadow(on);
    m.skyChanged = true;
}

void Renderer::setGroundLightsObject(bool on) {
    Impl& m = *mImpl;
    if (!m.ground.present() || m.ground.plane().lightsObject == on) return;
    m.ground.setLightsObject(on);
}

void Renderer::setPlate(std::optional<ImageRGBA> plate) {
    ++mImpl->backgroundVersion;
    if (plate)
        mImpl->plate.set(*plate);
    else
        mImpl->plate.clear();
}

void Renderer::setPlate(const ImageRGBA& plate) {
    ++mImpl->backgroundVersion;
    mImpl->plate.set(plate);
}

void Renderer::setPost(std::optional<post::PostSettings> settings, float brighten, float darken) {
    Impl& m = *mImpl;
    m.postSettings = std::move(settings);
    if (m.postSettings) {
        if (!m.gpuPost) m.gpuPost = std::make_unique<post::GpuPost>();
        m.gpuPost->setAdaptation(brighten, darken);
    }
    m.postDone = false;
}

void Renderer::setShEveryFrame(bool on) {
    mImpl->environment.setProjectEveryFrame(on);
}

void Renderer::projectSh(float dt) {
    FrameContext ctx;
    ctx.dt = dt;
    mImpl->run("sh projection", "sh projection", ctx);
}

void Renderer::computeAo() {
    mImpl->run("ambient occlusion", "ambient occlusion", FrameContext{});
}

void Renderer::drawFrame(const Camera& camera) {
    Impl& m = *mImpl;
    m.postDone = false;
    m.layersDrawn = false;
    if (!m.targets.ready()) throw Error("Renderer: resize() was not called");
    if (!m.onObjectDepth) m.chooseAntialiasing();  // (the shadow layer draws on the object layer's targets)
    if (!m.onObjectDepth && !m.sameFrame) ++m.frame;
    FrameContext ctx;
    ctx.cameraPosition = camera.position;
    ctx.viewProj =
        camera.projection(static_cast<float>(m.targets.width()) / static_cast<float>(m.targets.height())) *
        camera.view();
    ctx.toEnv = m.environment.toEnv();
    m.frameViewProj = ctx.viewProj;
    m.run("shadow maps", "shadow maps", ctx);
    // On the object layer's depth (the shadow layer), one sample a pixel: nothing to resolve.
    glBindFramebuffer(GL_FRAMEBUFFER,
                      m.onObjectDepth ? m.targets.oneSampleFramebuffer() : m.targets.msaaFramebuffer());
    glViewport(0, 0, m.targets.width(), m.targets.height());
    // The shadow layer multiplies white; the object layer draws over nothing. On the object layer's
    // depth, only the colour is cleared.
    const float clear = m.layer == Impl::Layer::Shadow ? 1.0f : 0.0f;
    glClearColor(clear, clear, clear, clear);
    glClearDepth(1.0);
    glDepthMask(GL_TRUE);  // glClear honours the depth mask, which the background pass leaves off
    glClear(m.onObjectDepth ? GL_COLOR_BUFFER_BIT : GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    m.run("background", m.onObjectDepth ? "object and ground" : "msaa resolve", ctx);
    gpu::checkGlError("Renderer::drawFrame");
}

void Renderer::applyPost(float dt) {
    Impl& m = *mImpl;
    m.postDone = false;
    if (!m.postSettings) return;
    FrameContext ctx;
    ctx.dt = dt;
    m.run("post chain", "post chain", ctx);
}

void Renderer::render(const Camera& camera, float dt) {
    projectSh(dt);
    computeAo();
    drawFrame(camera);
    applyPost(dt);
}

void Renderer::Impl::drawLayers(Renderer& self, const Camera& camera, Image<float>* depth) {
    const auto draw = [&](Layer l, bool onDepth) {
        const ScopedValue<Layer> drawn(layer, l);
        const ScopedValue<bool> depthOnly(onObjectDepth, onDepth);
        self.drawFrame(camera);
    };
    draw(Layer::Object, false);
    targets.keepResolved();
    targets.resolveDepth();
    // Depth: the object layer's depth buffer, one sample, as distance along the view axis.
    if (depth) *depth = targets.readDepth(camera);
    // The shadow layer on that depth, at one sample a pixel: the object hides the catcher without being
    // drawn again. The ratio is smooth, and its only geometric edge is the object's silhouette, where the
    // object layer's coverage takes over: a pixel whose centre sample sees the ground gets the ground's own
    // ratio (MSAA would average it with the 1 of the covered samples, too bright under (1 - coverage)).
    // On llvmpipe this halves the layer's cost.
    draw(Layer::Shadow, true);
    layersDrawn = true;
    gpu::checkGlError("Renderer::drawLayers");
}

ArPasses Renderer::renderLayers(const Camera& camera, bool depth) {
    ArPasses out;
    mImpl->drawLayers(*this, camera, depth ? &out.depth : nullptr);
    out.object = mImpl->targets.readKept();
    out.shadow = readHdr();
    return out;
}

void Renderer::drawLayers(const Camera& camera) {
    mImpl->drawLayers(*this, camera, nullptr);
}

LayerTextures Renderer::layerTextures() const {
    const Impl& m = *mImpl;
    if (!m.layersDrawn) throw Error("Renderer: no layers drawn (drawLayers or renderLayers first)");
    return {m.targets.kept(), m.targets.resolved(), m.targets.width(), m.targets.height()};
}

ArPasses Renderer::renderPasses(const Camera& camera) {
    ArPasses out = renderLayers(camera, true);
    {
        const ScopedValue<bool> same(mImpl->sameFrame, true);
        drawFrame(camera);
    }
    gpu::checkGlError("Renderer::renderPasses");
    return out;
}

ImageRGBA Renderer::readHdr() const {
    return mImpl->targets.readHdr();
}

std::vector<unsigned char> Renderer::readDisplay(float exposureEv) {
    mImpl->encodeDisplay(exposureEv);
    std::vector<unsigned char> out = mImpl->targets.readDisplay();
    gpu::checkGlError("Renderer::readDisplay");
    return out;
}

void Renderer::presentTo(unsigned framebuffer, int x, int y, int width, int height, float exposureEv) {
    Impl& m = *mImpl;
    m.encodeDisplay(exposureEv);
    const GLenum filter = width == m.targets.width() && height == m.targets.height() ? GL_NEAREST : GL_LINEAR;
    glBlitNamedFramebuffer(m.targets.displayFramebuffer(), framebuffer, 0, 0, m.targets.width(),
                           m.targets.height(), x, y, x + width, y + height, GL_COLOR_BUFFER_BIT, filter);
    gpu::checkGlError("Renderer::presentTo");
}

void Renderer::setTiming(bool on) {
    mImpl->timer.enable(on);
}

PassTimings Renderer::lastGpuTimings() const {
    return mImpl->timer.gpu();
}

PassTimings Renderer::lastTimings() const {
    return mImpl->timer.wall();
}

std::vector<PassInfo> Renderer::framePasses() const {
    std::vector<PassInfo> out;
    for (const FramePass& p : mImpl->passes) out.push_back(p.info);
    return out;
}

const std::vector<sh::Light>& Renderer::lights() const {
    return mImpl->environment.lights();
}

int Renderer::width() const {
    return mImpl->targets.width();
}

int Renderer::height() const {
    return mImpl->targets.height();
}

// The inspection interface (render/Inspection.h).

const envmap::EnvMap& RendererInspection::environment() const {
    return mRenderer.mImpl->environment.env();
}

const envmap::EnvMap& RendererInspection::residual() const {
    return mRenderer.mImpl->environment.residual();
}

const sh::ShCoeffs& RendererInspection::shOffset() const {
    return mRenderer.mImpl->environment.shOffset();
}

const envmap::PrefilteredCube& RendererInspection::prefiltered() const {
    return mRenderer.mImpl->environment.cpuCube();
}

envmap::PrefilteredCube RendererInspection::readPrefiltered() const {
    return mRenderer.mImpl->environment.prefilter().read();
}

const Image<glm::vec2>& RendererInspection::dfg() const {
    return mRenderer.mImpl->dfgTable;
}

void RendererInspection::readShCoefficients(sh::ShCoeffs& radiance, sh::ShCoeffs& irradiance) const {
    mRenderer.mImpl->environment.projection().read(radiance, irradiance);
}

std::vector<float> RendererInspection::readAo() const {
    return mRenderer.mImpl->object.readAo();
}

std::vector<glm::vec3> RendererInspection::readBounce() const {
    return mRenderer.mImpl->object.readBounce();
}

std::vector<glm::vec3> RendererInspection::readGroundLight() const {
    return mRenderer.mImpl->object.readGroundLight();
}

glm::vec3 RendererInspection::groundAlbedo() const {
    const Renderer::Impl& m = *mRenderer.mImpl;
    return m.ground.present() && m.environment.ready()
               ? m.ground.albedo(m.environment.above(), m.environment.below())
               : glm::vec3(0.0f);
}

sh::Band4 RendererInspection::band4() const {
    return mRenderer.mImpl->environment.band4();
}

bool RendererInspection::aoOnGpu() const {
    return mRenderer.mImpl->object.aoOnGpu();
}

std::vector<float> RendererInspection::readGroundAo() const {
    const Renderer::Impl& m = *mRenderer.mImpl;
    return m.ground.present() ? m.ground.ao() : std::vector<float>{};
}

int RendererInspection::shProjections() const {
    return mRenderer.mImpl->environment.projections();
}

glm::ivec2 RendererInspection::bakedGroundTexels() const {
    return mRenderer.mImpl->shadows.groundTexels();
}

bool RendererInspection::objectVisibilityRead() const {
    return mRenderer.mImpl->visibilityRead;
}

int RendererInspection::shadowedLightCount() const {
    const Renderer::Impl& m = *mRenderer.mImpl;
    return m.shadows.count(m.environment.lights().size(), m.object);
}

post::Exposure RendererInspection::postExposure() const {
    const Renderer::Impl& m = *mRenderer.mImpl;
    return m.gpuPost ? m.gpuPost->readExposure() : post::Exposure{};
}

ImageRGBA RendererInspection::readPostLinear() const {
    const Renderer::Impl& m = *mRenderer.mImpl;
    if (!m.postDone) throw Error("Renderer: no post result (setPost, then render or applyPost)");
    const ImageRGBA raw = m.gpuPost->readResult();
    ImageRGBA img(raw.width(), raw.height());
    for (int y = 0; y < raw.height(); ++y)
        for (int x = 0; x < raw.width(); ++x) img.at(x, y) = raw.at(x, raw.height() - 1 - y);
    return img;
}

}  // namespace arlight::render
