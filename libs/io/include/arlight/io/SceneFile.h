#pragma once
// Scene files (JSON), documented key by key in docs/scene-format.md. Every key is optional; unknown keys
// and values of the wrong type or range are errors naming the file and the key ("scene.json: key
// 'camera.fov' must be a number between 1 and 179"). Relative paths are relative to the scene file.

#include <filesystem>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <optional>
#include <string>

namespace arlight::io {

/// Everything a scene file can say; defaults are the documented ones.
struct SceneDesc {
    struct Environment {
        std::filesystem::path file;
        std::string projection = "auto";  ///< auto | latlong | mirrorball | angular | hcross | vcross
        float rotationDegrees = 0.0f;     ///< about +Y
        float intensity = 1.0f;           ///< radiance scale
        std::string lights = "auto";      ///< lights extracted from the probe: off | auto | a count
        std::string sequence;             ///< a probe per frame: a file pattern with one %d field ("" = none)
        std::filesystem::path video;      ///< a video of a mirror ball, one environment per frame ("" = none)
        std::string ball = "detect";      ///< the ball's outline in the video: "CX,CY,R" in pixels, or detect
        float smoothing = 0.25f;  ///< seconds: time constant of the SH smoothing over frames (0 = off)
    } environment;
    struct Model {
        std::filesystem::path file;
        glm::vec3 position{0.0f};      ///< metres, world
        float rotationDegrees = 0.0f;  ///< about +Y
        float scale = 1.0f;
        bool fit = true;  ///< centre the model and scale its largest side to `scale` metres
    } model;
    struct MaterialOverride {
        bool enabled = false;  ///< false: use the file's materials
        std::string preset;    ///< diffuse | glossy | mirror | metal | "" (from the keys)
        glm::vec4 baseColor{0.8f, 0.8f, 0.8f, 1.0f};
        float metallic = 0.0f, roughness = 0.5f, reflectance = 0.5f;
    } material;
    struct Camera {
        std::optional<glm::vec3> position;  ///< none: orbit framing the model
        glm::vec3 target{0.0f};
        glm::vec3 up{0.0f, 1.0f, 0.0f};  ///< with position: the picture's up (arlight pose prints it)
        float fovDegrees = 40.0f;        ///< vertical
        float yawDegrees = 20.0f, pitchDegrees = 10.0f;  ///< orbit angles when position is absent
        float distance = 0.0f;                           ///< orbit distance; 0 = frame the model
    } camera;
    struct Output {
        int width = 960, height = 540;
        int samples = 4;        ///< MSAA samples (1, 2, 4, 8)
        float exposure = 0.0f;  ///< EV added before display encoding
    } output;
    struct Sh {
        std::string method = "exact";  ///< exact | uniform
        int samples = 32;              ///< N of the uniform N x N sampling
        std::string window = "off";    ///< off | auto | a width as text (e.g. "4")
    } sh;
    struct Specular {
        int size = 128, levels = 6, samples = 128;
    } specular;
    /// Ambient occlusion; an absent key keeps ao::Settings' default (docs/scene-format.md lists them).
    struct Ao {
        bool enabled = true;
        std::optional<std::string> method;  ///< pairs | tree
        std::optional<int> passes;          ///< 1, 2, 3
        std::optional<std::string> shadow;  ///< bunnell | disc | triangle
        std::optional<std::string> blend;   ///< last | average | weighted | minmax
        std::optional<std::string> side;    ///< back | front: which face of an element blocks light
        std::optional<float> opening;       ///< tree: node used whole beyond this many radii
        std::optional<float> blendBand;     ///< tree: parent/children blend band (fraction)
        std::optional<float> nearDistance;  ///< triangle: exact within this many disc radii
        std::string device = "auto";        ///< auto | gpu | cpu
    } ao;
    /// The post chain (docs/scene-format.md); output.exposure is its EV (compensation when metered).
    struct Post {
        bool present = false;  ///< the file has a "post" object
        bool enabled = true;
        std::string op = "reinhard";            ///< reinhard | aces | neutral | linear
        std::string key = "0.18";               ///< a number or "auto"
        std::string white = "auto";             ///< a number (exposed units) or "auto"
        std::string exposure = "auto";          ///< auto (metered, key) | manual (2^output.exposure)
        int samples = 0;                        ///< metering grid N (the paper's 64), 0 = every pixel
        std::string bloom = "off";              ///< off | paper | modern
        std::string glare = "off";              ///< off | cross | snow | sunny
        float brighten = 0.6f, darken = 0.25f;  ///< adaptation half-lives, seconds
    } post;
    /// Shadows of the lights extracted from the probe (render::ShadowSettings).
    struct Shadows {
        int lights = 4;      ///< the brightest this many lights cast shadows (0 .. 4)
        int mapSize = 1024;  ///< texels per side
        int blockerSamples = 16, filterSamples = 32;  ///< PCSS taps
    } shadows;
    /// A background plate for AR compositing: a photograph behind the object, and its camera.
    struct Background {
        std::filesystem::path file;        ///< PNG, JPEG (sRGB), EXR, HDR ("" = none: the environment)
        std::filesystem::path intrinsics;  ///< OpenCV calibration YAML/XML ("" = the camera's fov)
        std::string match =
            "off";  ///< off | auto: the probe's intensity matched to the plate (render/PlateMatch.h)
        float matchHalfLife = 0.5f;  ///< seconds: how fast the automatic match follows a video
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
    } ground;
    struct Animation {
        std::string deform = "none";  ///< none | twist | bend
        float amountDegrees = 0.0f;   ///< peak twist (end to end) or bend angle
        float period = 2.0f;          ///< seconds per cycle
        int frames = 1;               ///< frames rendered by `arlight render`
        float fps = 30.0f;
    } animation;
};

/// Reads and validates a scene file; throws Error naming the file and key.
SceneDesc readSceneFile(const std::filesystem::path& path);

/// Parses scene JSON text (origin names the source in errors; base resolves relative paths).
SceneDesc parseScene(const std::string& text, const std::string& origin, const std::filesystem::path& base);

}  // namespace arlight::io
