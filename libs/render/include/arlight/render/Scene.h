#pragma once
// Scene: a scene description (render::SceneDesc) loaded into memory and handed to a Renderer.

#include <optional>

#include "arlight/envmap/EnvMap.h"
#include "arlight/io/Mesh.h"
#include "arlight/render/Deformation.h"
#include "arlight/render/Renderer.h"
#include "arlight/render/SceneFile.h"

namespace arlight::render {

/// Everything a frame needs, loaded and validated on the CPU.
struct Scene {
    envmap::EnvMap environment;
    EnvironmentSettings environmentSettings;
    io::Mesh mesh;
    glm::mat4 model{1.0f};
    Camera camera;
    std::optional<MaterialOverride> material;
    ShMethod shMethod = ShMethod::Exact;
    int shSamples = 32;
    glm::vec3 shWindow{1.0f};  ///< Lanczos factors per band (1 = off)
    double shWindowWidth = 0;  ///< 0 = off
    int width = 960, height = 540, samples = 4;
    Antialiasing antialias = Antialiasing::Auto;
    float exposure = 0.0f;
    AoOptions ao;
    ShadowSettings shadows;
    std::optional<GroundPlane> ground;
    std::optional<ImageRGBA> plate;          ///< background plate (AR); the frame is its size
    std::optional<post::PostSettings> post;  ///< none: HDR times 2^exposure, clamped
    float brighten = 0.6f, darken = 0.25f;
    Deformation deformation;
    int frames = 1;
    float fps = 30.0f;
    float shSmoothing = 0.25f;  ///< seconds (environment.smoothing), used over frame sequences
};

/// Loads the files a description names and derives the model transform and camera; throws Error.
/// `environment`, when given, replaces the description's environment file (the first frame of a probe
/// sequence or a ball video); `plate` likewise replaces reading background.file (the first frame of a
/// video plate, undistorted: capture::PlateSource). With a board in the background, the board's plane is
/// the ground (world y = 0) and the model stands on it: its lowest point at model.position.y.
Scene loadScene(const SceneDesc& desc, std::optional<envmap::EnvMap> environment = std::nullopt,
                std::optional<ImageRGBA> plate = std::nullopt);

/// The material override a scene's material section describes.
MaterialOverride materialOverride(const SceneDesc::Material& material);
/// The post chain a scene describes (its EV from output.exposure), or none when it is off.
std::optional<post::PostSettings> postSettings(const SceneDesc& desc);

/// Gives a loaded scene to a renderer (size, environment, mesh, material, SH projection, AO).
void applyScene(Renderer& renderer, const Scene& scene);

/// Moves the mesh to frame `frame` of the scene's animation (time frame / fps); nothing when static.
void applyFrame(Renderer& renderer, const Scene& scene, int frame);
/// Moves the mesh to `seconds` into the scene's animation (the viewer's clock); nothing when static.
void applyTime(Renderer& renderer, const Scene& scene, float seconds);

}  // namespace arlight::render
