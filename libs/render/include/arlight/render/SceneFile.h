#pragma once
// Scene files (JSON), documented key by key in docs/scene-format.md (generated from the declarations:
// `arlight settings --markdown`). Every key is optional; unknown keys and values of the wrong type or range
// are errors naming the file and the key ("scene.json: key 'camera.fov' must be a number between 1 and
// 179"). Relative paths are relative to the scene file.
//
// Each section is a typed struct, declared once in a settings::Schema (core/Settings.h) by the module that
// owns it - post::postSchema(), ao::settingsSchema() inside the AO options, the rest here - and the
// parser, the command-line flags, the viewer's `--set` and panel and the docs all bind to sceneSections().

#include <filesystem>
#include <glm/vec3.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "arlight/core/Settings.h"
#include "arlight/envmap/Projection.h"
#include "arlight/post/Post.h"
#include "arlight/render/Deformation.h"
#include "arlight/render/Renderer.h"
#include "arlight/sh/Lights.h"

namespace arlight::render {

/// Everything a scene file can say; defaults are the documented ones.
struct SceneDesc {
    struct Environment {
        std::filesystem::path file;
        std::optional<envmap::Projection> projection;  ///< none: guessed from the image's shape
        float rotationDegrees = 0.0f;                  ///< about +Y
        float intensity = 1.0f;                        ///< radiance scale
        sh::LightOptions lights;                       ///< lights extracted from the probe (maxLights 0: off)
        std::filesystem::path sequence;  ///< a probe per frame: a file pattern with one %d field ("" = none)
        std::filesystem::path video;     ///< a video of a mirror ball, one environment per frame ("" = none)
        std::string ball = "detect";     ///< the ball's outline in the video: "CX,CY,R" in pixels, or detect
        float smoothing = 0.25f;         ///< seconds: time constant of the SH smoothing over frames (0 = off)
    } environment;
    struct Model {
        std::filesystem::path file;
        glm::vec3 position{0.0f};      ///< metres, world
        float rotationDegrees = 0.0f;  ///< about +Y
        float scale = 1.0f;
        bool fit = true;             ///< centre the model and scale its largest side to `scale` metres
        std::filesystem::path root;  ///< the folder the model's files may come from ("" = the model's own)
    } model;
    struct Material {
        bool enabled = false;  ///< false: use the file's materials (the section present: true)
        std::string preset;    ///< diffuse | glossy | mirror | metal | "" (from the keys)
        glm::vec3 baseColor{0.8f};
        float metallic = 0.0f, roughness = 0.5f, reflectance = 0.5f;
    } material;
    struct CameraDesc {
        std::optional<glm::vec3> position;  ///< none: orbit framing the model
        glm::vec3 target{0.0f};
        glm::vec3 up{0.0f, 1.0f, 0.0f};  ///< with position: the picture's up (arlight pose prints it)
        float fovDegrees = 40.0f;        ///< vertical
        float yawDegrees = 20.0f, pitchDegrees = 10.0f;  ///< orbit angles when position is absent
        float distance = 0.0f;                           ///< orbit distance; 0 = frame the model
    } camera;
    struct Output {
        int width = 960, height = 540;
        int samples = 4;                              ///< MSAA samples (1, 2, 4, 8)
        Antialiasing antialias = Antialiasing::Auto;  ///< Renderer::setAntialiasing
        float exposure = 0.0f;                        ///< EV added before display encoding
        std::string videoCodec = "auto";              ///< auto | h264 | mpeg4 | mjpeg (capture::VideoCodec)
        int videoQuality = 18;                        ///< H.264's constant rate factor, 0 (lossless) .. 51
    } output;
    struct Sh {
        ShMethod method = ShMethod::Exact;
        int samples = 32;     ///< N of the uniform N x N sampling
        double window = 0.0;  ///< Lanczos window width: 0 = off, < 0 = auto, else the width
    } sh;
    struct Specular {
        int size = 128, levels = 6, samples = 128;
    } specular;
    AoOptions ao;            ///< ambient occlusion (ao::Settings inside)
    post::PostOptions post;  ///< the post chain; output.exposure is its EV
    ShadowSettings shadows;  ///< shadows of the lights extracted from the probe
    /// A background plate for AR compositing: a photograph behind the object, and its camera.
    struct Background {
        std::filesystem::path file;        ///< PNG, JPEG (sRGB), EXR, HDR ("" = none: the environment)
        std::filesystem::path intrinsics;  ///< OpenCV calibration YAML/XML ("" = the camera's fov)
        std::string match =
            "off";  ///< off | auto: the probe's intensity matched to the plate (render/PlateMatch.h)
        float matchHalfLife = 0.5f;  ///< seconds: how fast the automatic match follows a video
        /// The output's geometry with a distorted calibration: "original" (the plate's own pixels, the
        /// object distorted into them, capture/Lens.h) or "undistorted" (the plate undistorted).
        std::string camera = "original";
        /// The plate's look on the object (capture/PlateLook.h): its colour (white balance and saturation,
        /// with the automatic match), its blur, its noise.
        bool matchColor = true, matchBlur = true, matchNoise = true;
        /// Where the AR picture is composited over the plate for an 8-bit output: "gpu"
        /// (capture::GpuPlateComposite), "cpu" (capture::compositeOverPlate), or "auto": the GPU unless the
        /// GL renderer is a software rasteriser.
        std::string composite = "auto";
        /// The camera's pose found in the plate (capture::BoardTarget): a chessboard "COLSxROWS" with its
        /// square side; an ArUco dictionary with its marker side; or a ChArUco board "COLSxROWS" with both
        /// sides (and `aruco` its dictionary). The board is the world's ground.
        struct Board {
            std::string chessboard, aruco, charuco;
            float square = 0.0f, markerLength = 0.0f;
            bool present() const { return !chessboard.empty() || !aruco.empty() || !charuco.empty(); }
        } board;
    } background;
    /// A ground receiver under the model (render::GroundPlane); present in the file: on.
    struct Ground {
        bool enabled = false;
        std::optional<bool> catcher;  ///< a shadow catcher; none: one when there is a background
        std::optional<float> height;  ///< world Y; none: the model's lowest point
        float size = 0.0f;            ///< side in metres; 0: eight times the model's bounding radius
        glm::vec3 baseColor{0.5f};
        float metallic = 0.0f, roughness = 1.0f, reflectance = 0.0f;
        std::filesystem::path proxy;  ///< a mesh of the real surroundings, world metres, instead of the plane
        bool environmentShadow = true;  ///< the occlusion weighed by the sky's light (GroundPlane)
        bool lightsObject = true;       ///< the ground's light onto the object (GroundPlane)
    } ground;
    struct Animation {
        DeformKind deform = DeformKind::None;
        float amountDegrees = 0.0f;  ///< peak twist (end to end) or bend angle
        float period = 2.0f;         ///< seconds per cycle
        int frames = 1;              ///< frames rendered by `arlight render`
        float fps = 30.0f;
    } animation;

    /// The sections the file had (top-level keys), e.g. "post".
    std::set<std::string> present;
    /// Whether the file had section `name`.
    bool has(const std::string& name) const { return present.count(name) > 0; }
    /// The files the scene reads (probe, probe video, plate, calibration, model, proxy), for refusing an
    /// output that would overwrite one; a probe sequence's pattern is not expanded.
    std::vector<std::filesystem::path> inputFiles() const {
        return {environment.file,      environment.video, background.file,
                background.intrinsics, model.file,        ground.proxy};
    }
};

/// Every section of a scene description, bound to `desc`, in the scene file's order.
std::vector<settings::Section> sceneSections(SceneDesc& desc);

/// Sets one setting from text by its key path ("post.bloom", "ao.passes"); throws Error naming `origin`
/// ("--bloom: must be one of off, paper, modern (got 'x')").
void setSceneValue(SceneDesc& desc, const std::string& key, const std::string& text,
                   const std::string& origin);

/// The Markdown reference of every scene key (docs/scene-format.md).
std::string sceneReference();

/// Reads and validates a scene file; throws Error naming the file and key.
SceneDesc readSceneFile(const std::filesystem::path& path);

/// Parses scene JSON text (origin names the source in errors; base resolves relative paths).
SceneDesc parseScene(const std::string& text, const std::string& origin, const std::filesystem::path& base);

/// Puts `model` in a shipped scene (a demo, the viewer's default) in place of the scene's own model, as
/// glTF viewers show a file: with its own materials, since the scene's `material` section was chosen for the
/// model it replaces, and a glTF at its authored size (glTF is in metres; an OBJ is still fitted). A user's
/// own scene file is not changed this way: what it says applies to whatever model it names.
void useModelInShippedScene(SceneDesc& desc, const std::filesystem::path& model);

}  // namespace arlight::render
