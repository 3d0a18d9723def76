#include "arlight/render/Scene.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>

#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/io/ImageIO.h"
#include "arlight/io/MeshIO.h"
#include "arlight/sh/Irradiance.h"
#include "arlight/sh/Projection.h"

namespace arlight::render {

namespace {

// The lowest world Y of the mesh under `model` (+inf for an empty mesh).
float lowestPoint(const io::Mesh& mesh, const glm::mat4& model) {
    float lowest = std::numeric_limits<float>::max();
    for (const glm::vec3& p : mesh.positions) lowest = std::min(lowest, (model * glm::vec4(p, 1.0f)).y);
    return lowest;
}

// The environment and its settings.
void loadEnvironment(const SceneDesc& d, std::optional<envmap::EnvMap> environment, Scene& s) {
    if (d.environment.file.empty() && !environment)
        throw Error("the scene names no environment (key 'environment.file' or --env)");
    s.environment = environment ? std::move(*environment)
                                : envmap::loadEnvMap(d.environment.file, d.environment.projection);
    s.shSmoothing = d.environment.smoothing;
    s.environmentSettings.rotation = static_cast<float>(d.environment.rotationDegrees * PI / 180.0);
    s.environmentSettings.intensity = d.environment.intensity;
    s.environmentSettings.lights = d.environment.lights;
    s.environmentSettings.specularSize = d.specular.size;
    s.environmentSettings.specularLevels = d.specular.levels;
    s.environmentSettings.specularSamples = d.specular.samples;
}

// Where the model stands in the world: its bounding sphere.
struct ModelBounds {
    glm::vec3 centre{0.0f};
    float radius = 0.0f;
};

// The model, optionally centred with its largest side scaled to `scale` metres; returns its bounding
// sphere in world units. No model: an empty mesh (a plate of the ground alone, for instance).
ModelBounds loadModel(const SceneDesc& d, Scene& s) {
    if (!d.model.file.empty()) {
        s.mesh = io::readMesh(d.model.file, d.model.root);
    } else {
        s.mesh.materials.emplace_back();
    }
    glm::vec3 lo, hi;
    s.mesh.bounds(lo, hi);
    glm::mat4 fit(1.0f);
    float radius = 0.5f * glm::length(hi - lo) * d.model.scale;
    if (d.model.fit) {
        const float side = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-9f});
        fit = glm::scale(glm::mat4(1.0f), glm::vec3(d.model.scale / side)) *
              glm::translate(glm::mat4(1.0f), -0.5f * (lo + hi));
        radius = 0.5f * glm::length(hi - lo) * d.model.scale / side;
    } else {
        fit = glm::scale(glm::mat4(1.0f), glm::vec3(d.model.scale));
    }
    s.model = glm::translate(glm::mat4(1.0f), d.model.position) *
              glm::rotate(glm::mat4(1.0f), static_cast<float>(d.model.rotationDegrees * PI / 180.0),
                          glm::vec3(0, 1, 0)) *
              fit;
    if (d.background.board.present() && !s.mesh.positions.empty()) {
        // On the board: the lowest point at the offset's height.
        const float lowest = lowestPoint(s.mesh, s.model);
        s.model =
            glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, d.model.position.y - lowest, 0.0f)) * s.model;
    }
    return {glm::vec3(s.model * glm::vec4(0.5f * (lo + hi), 1.0f)), radius};
}

// AR: a plate behind the object, a shadow-catching ground under it unless the scene says otherwise.
void loadPlateAndGround(const SceneDesc& d, std::optional<ImageRGBA> plate, float radius, Scene& s) {
    SceneDesc::Ground g = d.ground;
    if (plate) {
        s.plate = std::move(plate);
    } else if (!d.background.file.empty()) {
        s.plate = io::readImage(d.background.file);
    }
    // (Without an object there is nothing to catch.)
    if (s.plate && !s.mesh.positions.empty() && !g.enabled && !g.catcher) g.enabled = true;
    if (!g.enabled) return;
    GroundPlane ground;
    ground.height = g.height ? *g.height : (s.mesh.positions.empty() ? 0.0f : lowestPoint(s.mesh, s.model));
    ground.size = g.size > 0.0f ? g.size : 8.0f * std::max(radius, 1e-3f);
    ground.material = MaterialOverride{g.baseColor, g.metallic, g.roughness, g.reflectance};
    ground.catcher = g.catcher.value_or(s.plate.has_value());
    ground.environmentShadow = g.environmentShadow;
    ground.lightsObject = g.lightsObject;
    if (!g.proxy.empty()) ground.proxy = io::readMesh(g.proxy);
    s.ground = ground;
}

// The camera: explicit, or an orbit that frames the model's bounding sphere.
void placeCamera(const SceneDesc& d, const ModelBounds& model, Scene& s) {
    const float fov = static_cast<float>(d.camera.fovDegrees * PI / 180.0);
    if (d.camera.position) {
        s.camera.position = *d.camera.position;
        s.camera.target = d.camera.target;
        if (!(glm::length(d.camera.up) > 0.0f)) throw Error("the scene's camera.up has no direction");
        const glm::vec3 view = d.camera.target - *d.camera.position;
        if (!(glm::length(view) > 0.0f))
            throw Error("the scene's camera.position is its camera.target: the camera looks nowhere");
        if (glm::length(glm::cross(glm::normalize(view), glm::normalize(d.camera.up))) < 1e-6f)
            throw Error("the scene's camera.up is parallel to the view direction");
        s.camera.up = glm::normalize(d.camera.up);
        s.camera.fovY = fov;
        return;
    }
    const glm::vec3 target = model.centre + d.camera.target;
    const float aspect = s.plate
                             ? static_cast<float>(s.plate->width()) / static_cast<float>(s.plate->height())
                             : static_cast<float>(d.output.width) / static_cast<float>(d.output.height);
    const float halfFov = 0.5f * std::min(fov, 2.0f * std::atan(std::tan(0.5f * fov) * aspect));
    const float distance =
        d.camera.distance > 0 ? d.camera.distance : 1.05f * model.radius / std::sin(halfFov);
    s.camera = Camera::orbit(target, static_cast<float>(d.camera.yawDegrees * PI / 180.0),
                             static_cast<float>(d.camera.pitchDegrees * PI / 180.0), distance, fov);
}

// The SH projection and its window.
void setShProjection(const SceneDesc& d, Scene& s) {
    s.shMethod = d.sh.method;
    s.shSamples = d.sh.samples;
    s.shWindowWidth = d.sh.window < 0 ? sh::autoWindow(sh::projectExact(s.environment)) : d.sh.window;
    if (s.shWindowWidth > 0) {
        const auto f = sh::lanczosFactors(s.shWindowWidth);
        s.shWindow = glm::vec3(static_cast<float>(f[0]), static_cast<float>(f[1]), static_cast<float>(f[2]));
    }
}

}  // namespace

Scene loadScene(const SceneDesc& d, std::optional<envmap::EnvMap> environment,
                std::optional<ImageRGBA> plate) {
    Scene s;
    loadEnvironment(d, std::move(environment), s);
    const ModelBounds model = loadModel(d, s);
    s.shadows = d.shadows;
    validate(s.shadows);
    loadPlateAndGround(d, std::move(plate), model.radius, s);
    if (d.material.enabled) s.material = materialOverride(d.material);
    placeCamera(d, model, s);
    setShProjection(d, s);
    s.width = s.plate ? s.plate->width() : d.output.width;
    s.height = s.plate ? s.plate->height() : d.output.height;
    s.samples = d.output.samples;
    s.antialias = d.output.antialias;
    s.exposure = d.output.exposure;
    s.ao = d.ao;
    ao::validate(s.ao.settings);
    s.post = postSettings(d);
    s.brighten = d.post.brighten;
    s.darken = d.post.darken;
    s.deformation.kind = d.animation.deform;
    s.deformation.amount = static_cast<float>(d.animation.amountDegrees * PI / 180.0);
    s.deformation.period = d.animation.period;
    s.frames = d.animation.frames;
    s.fps = d.animation.fps;
    return s;
}

MaterialOverride materialOverride(const SceneDesc::Material& m) {
    return MaterialOverride{m.baseColor, m.metallic, m.roughness, m.reflectance};
}

std::optional<post::PostSettings> postSettings(const SceneDesc& d) {
    if (!d.post.enabled) return std::nullopt;
    post::PostSettings p = d.post.settings;
    p.exposure.ev = d.output.exposure;
    return p;
}

void applyScene(Renderer& r, const Scene& s) {
    r.setAntialiasing(s.antialias);
    r.resize(s.width, s.height, s.samples);
    r.setEnvironment(s.environment, s.environmentSettings);
    r.setMesh(s.mesh, s.model);
    r.setMaterialOverride(s.material);
    r.setShProjection(s.shMethod, s.shSamples, s.shWindow);
    r.setShSmoothing(s.shSmoothing);
    r.setAmbientOcclusion(s.ao);
    r.setShadows(s.shadows);
    r.setGround(s.ground);
    r.setPlate(s.plate);
    r.setPost(s.post, s.brighten, s.darken);
}

void applyFrame(Renderer& r, const Scene& s, int frame) {
    applyTime(r, s, static_cast<float>(frame) / s.fps);
}

void applyTime(Renderer& r, const Scene& s, float seconds) {
    if (s.deformation.kind == DeformKind::None) return;
    std::vector<glm::vec3> positions, normals;
    deform(s.mesh, s.deformation, seconds, positions, normals);
    r.updateMeshVertices(positions, normals);
}

}  // namespace arlight::render
