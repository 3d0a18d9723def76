// The scene file's sections, declared once (core/Settings.h); post and ao declare their own.
#include "arlight/render/SceneFile.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "arlight/core/Error.h"
#include "arlight/io/MeshIO.h"
#include "arlight/io/SettingsFile.h"

namespace arlight::render {
namespace fs = std::filesystem;
using settings::Invalid;
using settings::Schema;
using settings::Value;
using D = SceneDesc;

namespace {

// The environment's lights and its per-frame sources (a probe sequence, a ball video).
void declareLightsAndSources(Schema<D::Environment>& s) {
    s.custom(
         "lights", "off \\| auto \\| count",
         "Lights extracted from the probe ([lights.md](lights.md)): `off`, `auto` (up to 8, automatic "
         "threshold) or a count 0 to 64",
         [](D::Environment& e, const Value& v) {
             if (const double* d = std::get_if<double>(&v)) {
                 if (*d < 0 || *d > 64 || *d != std::trunc(*d)) throw Invalid("must be between 0 and 64");
                 e.lights.maxLights = static_cast<int>(*d);
                 return;
             }
             const std::string* t = std::get_if<std::string>(&v);
             if (!t) throw Invalid("must be off, auto or a light count");
             try {
                 e.lights = sh::parseLights(*t, "lights");
             } catch (const Error&) {
                 throw Invalid("must be off, auto or a light count (got '" + *t + "')");
             }
         },
         [](const D::Environment& e) {
             if (e.lights.maxLights == 0) return std::string("\"off\"");
             if (e.lights.maxLights == sh::LightOptions{}.maxLights) return std::string("\"auto\"");
             return std::to_string(e.lights.maxLights);
         })
        .flag = "--lights";
    s.path("sequence", &D::Environment::sequence,
           "A probe per frame: a file pattern with one `%d` field (`probes/frame_%04d.exr`); replaces "
           "`file`")
        .flag = "--env-sequence";
    s.path("video", &D::Environment::video,
           "A video of a mirror ball, one environment per frame (OpenCV videoio); replaces `file`")
        .flag = "--env-video";
    s.custom(
         "ball", "\"detect\" \\| [cx, cy, r]",
         "The ball's outline in the video, pixels (x right, y down), or found in the first frame",
         [](D::Environment& e, const Value& v) {
             if (std::holds_alternative<std::vector<double>>(v)) {
                 const glm::vec3 b = settings::vec3Of(v);
                 e.ball = std::to_string(b.x) + "," + std::to_string(b.y) + "," + std::to_string(b.z);
                 return;
             }
             const std::string* t = std::get_if<std::string>(&v);
             if (!t) throw Invalid("must be \"detect\" or an array of 3 numbers");
             e.ball = *t;  // "detect", or CX,CY,R from a flag (checked where the video is opened)
         },
         [](const D::Environment& e) { return "\"" + e.ball + "\""; })
        .flag = "--ball";
    s.number("smoothing", &D::Environment::smoothing, 0, 1e4,
             "Time constant of the SH coefficients' smoothing over frames (0: off)", "s")
        .flag = "--smoothing";
}

const Schema<D::Environment>& environmentSchema() {
    static const Schema<D::Environment> schema = [] {
        Schema<D::Environment> s("The light probe: an HDR image of the surroundings, or one per frame.");
        s.path("file", &D::Environment::file,
               "HDR light probe: EXR, HDR, PNG, JPEG; a path with `{face}` is six cube faces `px nx py ny pz "
               "nz`")
            .flag = "--env";
        s.choice("projection", &D::Environment::projection,
                 std::vector<std::pair<std::string, std::optional<envmap::Projection>>>{
                     {"auto", std::nullopt},
                     {"latlong", envmap::Projection::LatLong},
                     {"mirrorball", envmap::Projection::MirrorBall},
                     {"angular", envmap::Projection::Angular},
                     {"hcross", envmap::Projection::HorizontalCross},
                     {"vcross", envmap::Projection::VerticalCross},
                     {"cross", envmap::Projection::HorizontalCross}},
                 "`auto`: from the aspect ratio (2:1 lat-long, 1:1 mirror ball, 4:3 / 3:4 cross); `cross` is "
                 "`hcross`");
        auto& rotation = s.number(
            "rotation", &D::Environment::rotationDegrees, -3600, 3600,
            "About +Y; the environment seen along d is the file's seen along rotateY(d, -rotation)", "deg");
        rotation.control = "env.rotation", rotation.uiLo = -180, rotation.uiHi = 180;
        rotation.flag = "--env-rotation";
        auto& intensity = s.number("intensity", &D::Environment::intensity, 0, 1e6,
                                   "Radiance scale (with `background.match auto`: scales the match)");
        intensity.flag = "--intensity", intensity.control = "env.intensity", intensity.uiLo = 0.05,
        intensity.uiHi = 8, intensity.uiLog = true;
        declareLightsAndSources(s);
        s.example =
            R"("environment": {"file": "../hdri/park.exr", "projection": "latlong", "rotation": 90, "intensity": 1.0})";
        return s;
    }();
    return schema;
}

const Schema<D::Model>& modelSchema() {
    static const Schema<D::Model> schema = [] {
        Schema<D::Model> s("The object: a mesh and where it stands.");
        s.path("file", &D::Model::file,
               "OBJ (+MTL), glTF 2.0 `.gltf` or `.glb`; none: no model (a ground alone, for a plate)")
            .flag = "--model";
        s.vec3("position", &D::Model::position, "World position", "m").flag = "--position";
        s.number("rotation", &D::Model::rotationDegrees, -3600, 3600, "Rotation about +Y", "deg").flag =
            "--rotation";
        s.number("scale", &D::Model::scale, 1e-6, 1e6, "With `fit`: the largest side; without: a plain scale",
                 "m")
            .flag = "--scale";
        s.boolean("fit", &D::Model::fit,
                  "Centre the model's bounding box at `position` and scale its largest side to `scale`")
            .flag = "--fit";
        s.path("root", &D::Model::root,
               "The folder the model's buffers, materials and textures may come from; none: the model's own "
               "folder "
               "and below (an asset library's shared `../textures` needs its parent)")
            .flag = "--model-root";
        s.example =
            R"("model": {"file": "../models/suzanne.obj", "position": [0, 0, 0], "rotation": 30, "scale": 1.0, "fit": true})";
        return s;
    }();
    return schema;
}

const Schema<D::Material>& materialSchema() {
    static const Schema<D::Material> schema = [] {
        Schema<D::Material> s(
            "Present: replaces every material of the model. Absent: the file's materials (glTF "
            "metallic-roughness, OBJ `Kd`/`map_Kd`/`Pr`/`Pm`).");
        s.onPresent([](D::Material& m) { m.enabled = true; });
        auto& enabled = s.boolean("enabled", &D::Material::enabled,
                                  "Override the model's materials (the section present: true)");
        enabled.control = "material";
        auto& preset = s.custom(
            "preset", "diffuse \\| glossy \\| mirror \\| metal",
            "`diffuse` (reflectance 0, roughness 1), `glossy` (roughness 0.25), `mirror` (metal, roughness "
            "0, base colour 0.95), `metal` (copper, roughness 0.3); the keys below change it",
            [](D::Material& m, const Value& v) {
                const std::string* t = std::get_if<std::string>(&v);
                if (!t) throw Invalid("must be a string");
                m.preset = *t;
                if (*t == "diffuse")
                    m.reflectance = 0.0f, m.roughness = 1.0f;
                else if (*t == "glossy")
                    m.roughness = 0.25f;
                else if (*t == "mirror")
                    m.metallic = 1.0f, m.roughness = 0.0f, m.baseColor = glm::vec3(0.95f);
                else if (*t == "metal")
                    m.metallic = 1.0f, m.roughness = 0.3f, m.baseColor = {0.95f, 0.64f, 0.54f};
                else
                    throw Invalid("must be one of diffuse, glossy, mirror, metal (got '" + *t + "')");
            },
            [](const D::Material& m) { return "\"" + m.preset + "\""; });
        const auto enable = [](void* self) { static_cast<D::Material*>(self)->enabled = true; };
        preset.flag = "--material", preset.afterSet = enable;
        auto& color = s.vec3("baseColor", &D::Material::baseColor, "Linear albedo (dielectric) or F0 (metal)",
                             "", true);
        color.control = "material.albedo", color.afterSet = enable;
        auto& metallic = s.number("metallic", &D::Material::metallic, 0, 1, "Metallic");
        metallic.control = "material.metallic", metallic.afterSet = enable;
        auto& roughness = s.number("roughness", &D::Material::roughness, 0, 1,
                                   "Perceptual, 0 (mirror) to 1 (matte); GGX alpha = roughness^2");
        roughness.control = "material.roughness", roughness.afterSet = enable;
        s.number("reflectance", &D::Material::reflectance, 0, 1,
                 "Dielectric F0 = 0.16 reflectance^2 (0.5 gives 4%); 0 makes a pure Lambertian surface");
        s.example =
            R"("material": {"preset": "glossy", "baseColor": [0.8, 0.8, 0.8], "roughness": 0.25, "metallic": 0, "reflectance": 0.5})";
        return s;
    }();
    return schema;
}

const Schema<D::CameraDesc>& cameraSchema() {
    static const Schema<D::CameraDesc> schema = [] {
        Schema<D::CameraDesc> s("The camera: placed, or an orbit that frames the model.");
        s.vec3("up", &D::CameraDesc::up,
               "With `position`: the picture's up direction (`arlight pose` prints position, target and up)");
        s.custom(
            "position", "[x, y, z]", "Eye position (m); absent: an orbit around the model that frames it",
            [](D::CameraDesc& c, const Value& v) { c.position = settings::vec3Of(v); },
            [](const D::CameraDesc& c) {
                return c.position ? "[" + settings::formatNumber(c.position->x) + ", " +
                                        settings::formatNumber(c.position->y) + ", " +
                                        settings::formatNumber(c.position->z) + "]"
                                  : std::string("none");
            });
        s.vec3("target", &D::CameraDesc::target,
               "Look-at point (with `position`), or an offset from the model centre (orbit)", "m");
        s.number("fov", &D::CameraDesc::fovDegrees, 1, 179, "Vertical field of view", "deg").flag = "--fov";
        s.number("yaw", &D::CameraDesc::yawDegrees, -3600, 3600, "Orbit: about +Y, from +Z toward +X", "deg");
        s.number("pitch", &D::CameraDesc::pitchDegrees, -89, 89, "Orbit: angle above the horizon", "deg");
        s.number("distance", &D::CameraDesc::distance, 0, 1e6,
                 "Orbit distance; 0 frames the model's bounding sphere", "m");
        s.example = R"("camera": {"fov": 40, "yaw": 30, "pitch": 8, "distance": 0}
"camera": {"position": [0, 0.3, 2.5], "target": [0, 0, 0], "fov": 35})";
        return s;
    }();
    return schema;
}

const Schema<D::Output>& outputSchema() {
    static const Schema<D::Output> schema = [] {
        Schema<D::Output> s("The frame (a background plate sets its size instead).");
        s.integer("width", &D::Output::width, 1, 16384, "Width", "px").flag = "--width";
        s.integer("height", &D::Output::height, 1, 16384, "Height", "px").flag = "--height";
        s.integer("samples", &D::Output::samples, 1, 8, "MSAA samples: 1, 2, 4 or 8");
        s.choice(
             "antialias", &D::Output::antialias,
             std::vector<std::pair<std::string, Antialiasing>>{
                 {"auto", Antialiasing::Auto}, {"msaa", Antialiasing::Msaa}, {"fxaa", Antialiasing::Fxaa}},
             "`msaa`: `samples` MSAA; `fxaa`: one sample a pixel and FXAA on the 8-bit picture (over a "
             "plate only where the renderer drew; an EXR stays unfiltered); `auto`: FXAA on a software "
             "rasteriser (llvmpipe, where MSAA multiplies every draw), MSAA elsewhere "
             "([post.md](post.md#anti-aliasing))")
            .flag = "--antialias";
        auto& ev = s.number("exposure", &D::Output::exposure, -30, 30,
                            "The HDR frame times 2^exposure before sRGB encoding (PNG only; EXR stays "
                            "linear); with the post chain metering, a compensation",
                            "EV");
        ev.flag = "--exposure", ev.control = "ev", ev.uiLo = -8, ev.uiHi = 8;
        s.choice(
             "videoCodec", &D::Output::videoCodec,
             std::vector<std::pair<std::string, std::string>>{
                 {"auto", "auto"}, {"h264", "h264"}, {"mpeg4", "mpeg4"}, {"mjpeg", "mjpeg"}},
             "A video's codec: `auto` is H.264 in .mp4, .m4v, .mov and .mkv (plays anywhere), Motion JPEG "
             "in .avi; `mpeg4` is MPEG-4 part 2 ([ar.md](ar.md#video-out))")
            .flag = "--video-codec";
        s.integer("videoQuality", &D::Output::videoQuality, 0, 51,
                  "H.264's constant rate factor: 0 lossless, 18 visually lossless, 23 x264's default, 51 the "
                  "smallest")
            .flag = "--video-quality";
        s.onValidate([](D::Output& o) {
            if (o.samples & (o.samples - 1)) throw Invalid("key 'output.samples' must be 1, 2, 4 or 8");
        });
        s.example = R"("output": {"width": 1280, "height": 720, "samples": 4, "exposure": -0.5})";
        return s;
    }();
    return schema;
}

const Schema<D::Sh>& shSchema() {
    static const Schema<D::Sh> schema = [] {
        Schema<D::Sh> s("Spherical-harmonic projection of the probe (9 coefficients).");
        s.choice("method", &D::Sh::method,
                 std::vector<std::pair<std::string, ShMethod>>{{"exact", ShMethod::Exact},
                                                               {"uniform", ShMethod::Uniform}},
                 "`exact`: every texel weighted by its solid angle; `uniform`: the paper's N x N sampling");
        s.integer("samples", &D::Sh::samples, 1, 4096, "N for `uniform`");
        s.custom(
            "window", "\"off\" \\| \"auto\" \\| width",
            "Lanczos window against ringing; auto: the least that "
            "keeps irradiance positive",
            [](D::Sh& h, const Value& v) {
                const double* d = std::get_if<double>(&v);
                const std::string* t = std::get_if<std::string>(&v);
                if (d && *d > 0)
                    h.window = *d;
                else if (t && *t == "off")
                    h.window = 0.0;
                else if (t && *t == "auto")
                    h.window = -1.0;
                else
                    throw Invalid("must be \"off\", \"auto\" or a positive number");
            },
            [](const D::Sh& h) {
                return h.window == 0.0
                           ? std::string("\"off\"")
                           : (h.window < 0 ? std::string("\"auto\"") : settings::formatNumber(h.window));
            });
        s.example = R"("sh": {"method": "uniform", "samples": 32, "window": "auto"})";
        return s;
    }();
    return schema;
}

const Schema<D::Specular>& specularSchema() {
    static const Schema<D::Specular> schema = [] {
        Schema<D::Specular> s("The GGX-prefiltered cube for reflections.");
        s.integer("size", &D::Specular::size, 1, 2048,
                  "Face side of the prefiltered cube's level 0 (a power of two)", "px");
        s.integer("levels", &D::Specular::levels, 1, 12,
                  "Mip levels; level l holds perceptual roughness l / (levels - 1)");
        s.integer("samples", &D::Specular::samples, 1, 65536,
                  "GGX importance samples per texel (mip-filtered)");
        s.onValidate([](D::Specular& p) {
            if (p.size & (p.size - 1)) throw Invalid("key 'specular.size' must be a power of two");
        });
        s.example = R"("specular": {"size": 128, "levels": 6, "samples": 128})";
        return s;
    }();
    return schema;
}

const Schema<AoOptions>& aoSchema() {
    static const Schema<AoOptions> schema = [] {
        Schema<AoOptions> s(ao::settingsSchema().doc());
        auto& enabled = s.boolean("enabled", &AoOptions::enabled, "Off: accessibility 1 everywhere");
        enabled.flag = "--ao", enabled.control = "ao";
        s.include(&AoOptions::settings, ao::settingsSchema());
        s.choice("device", &AoOptions::device,
                 std::vector<std::pair<std::string, AoDevice>>{
                     {"auto", AoDevice::Auto}, {"gpu", AoDevice::Gpu}, {"cpu", AoDevice::Cpu}},
                 "`gpu` (OpenGL compute), `cpu` (the reference, threaded), or `auto`: the GPU unless GL is a "
                 "software rasteriser (llvmpipe, softpipe, SwiftShader), where the CPU code is faster on the "
                 "same cores")
            .flag = "--ao-device";
        auto& bounce =
            s.integer("interreflection", &AoOptions::interreflection, 0, 2,
                      "Bounces of diffuse light between the model's own surfaces, carried by the AO's "
                      "surfels ([interreflection.md](interreflection.md)); 0: off. Needs the AO on");
        bounce.flag = "--interreflection", bounce.control = "ao.bounce";
        auto& rays = s.choice(
            "rays", &AoOptions::rays,
            std::vector<std::pair<std::string, AoRays>>{
                {"auto", AoRays::Auto}, {"on", AoRays::On}, {"off", AoRays::Off}},
            "`on`: ray trace the model's occlusion and interreflection (Embree, CPU) against its own "
            "triangles, "
            "weighed by the sky's light: closer to a path tracer, cast again when the model moves or "
            "deforms; "
            "`off`: the surfels (on `device`); `auto`: the rays until the mesh deforms, then the surfels "
            "([interreflection.md](interreflection.md#ray-traced-the-default))");
        rays.flag = "--ao-rays", rays.control = "ao.rays";
        s.example =
            R"("ao": {"enabled": true, "method": "tree", "passes": 2, "shadow": "triangle", "device": "auto", "interreflection": 2, "rays": "auto"})";
        return s;
    }();
    return schema;
}

const Schema<ShadowSettings>& shadowSchema() {
    static const Schema<ShadowSettings> schema = [] {
        Schema<ShadowSettings> s("Soft shadows of the lights extracted from the probe (docs/lights.md).");
        auto& lights = s.integer("lights", &ShadowSettings::lights, 0, kMaxShadowedLights,
                                 "The brightest this many lights cast shadows (0: none)");
        lights.flag = "--shadows", lights.control = "shadows";
        s.integer("mapSize", &ShadowSettings::mapSize, 256, 8192, "Shadow map side", "texels");
        s.integer("blockerSamples", &ShadowSettings::blockerSamples, 1, 64,
                  "Soft-shadow blocker-search taps");
        s.integer("filterSamples", &ShadowSettings::filterSamples, 1, 64,
                  "Soft-shadow filter taps (each a bilinear depth comparison)");
        s.example = R"("shadows": {"lights": 2, "mapSize": 2048})";
        return s;
    }();
    return schema;
}

const Schema<D::Background>& backgroundSchema() {
    static const Schema<D::Background::Board> board = [] {
        Schema<D::Background::Board> s(
            "The camera's pose found in the plate, every frame of a video (needs `intrinsics`): a chessboard "
            "with `square`, an ArUco marker with `markerLength`, or a ChArUco board with both. The board is "
            "the ground (y = 0) and replaces `camera`; the model stands on it, its lowest point at "
            "`model.position.y` ([ar.md](ar.md#the-pose-from-the-picture)).");
        using B = D::Background::Board;
        s.text("chessboard", &B::chessboard, "A chessboard: COLSxROWS inner corners");
        s.text("aruco", &B::aruco,
               "An ArUco marker's dictionary (DICT_4X4_50, ...); with charuco, its board's");
        s.text("charuco", &B::charuco,
               "A ChArUco board: COLSxROWS squares (dictionary `aruco`, default `DICT_4X4_50`)");
        s.number("square", &B::square, 1e-6, 1e3, "Square side", "m");
        s.number("markerLength", &B::markerLength, 1e-6, 1e3, "Marker side", "m");
        s.onValidate([](B& b) {
            if (!b.charuco.empty() && !b.chessboard.empty())
                throw Invalid("key 'background.board' has both 'chessboard' and 'charuco'");
            if (!b.charuco.empty() && !(b.square > 0.0f && b.markerLength > 0.0f))
                throw Invalid(
                    "key 'background.board' needs 'square' and 'markerLength' with a ChArUco board");
            if (b.charuco.empty() && b.chessboard.empty() == b.aruco.empty())
                throw Invalid(
                    "key 'background.board' needs either 'chessboard' (with 'square'), 'aruco' (with "
                    "'markerLength') or 'charuco' (with both)");
            if (!b.chessboard.empty() && !(b.square > 0.0f))
                throw Invalid("key 'background.board.square' is needed with a chessboard");
            if (b.charuco.empty() && !b.aruco.empty() && !(b.markerLength > 0.0f))
                throw Invalid("key 'background.board.markerLength' is needed with an ArUco marker");
        });
        s.example = R"("ground": {"size": 6, "baseColor": [0.45, 0.45, 0.45]})";
        return s;
    }();
    static const Schema<D::Background> schema = [] {
        Schema<D::Background> s("AR: a photograph or video behind the object, and its camera (docs/ar.md).");
        s.path("file", &D::Background::file,
               "The plate: PNG, JPEG (sRGB), EXR, HDR, or a video (`.mp4`, `.m4v`, `.mov`, `.mkv`, `.avi`; "
               "one plate per frame, its frame rate the animation's)")
            .flag = "--background";
        s.path("intrinsics", &D::Background::intrinsics,
               "OpenCV calibration (YAML or XML: `camera_matrix`, `distortion_coefficients`, `image_width`, "
               "`image_height`); a distorted plate is undistorted; without it `camera.fov` applies")
            .flag = "--intrinsics";
        s.choice("match", &D::Background::match,
                 std::vector<std::pair<std::string, std::string>>{{"off", "off"}, {"auto", "auto"}},
                 "`auto`: the probe's intensity matched to the plate's exposure "
                 "([ar.md](ar.md#lighting-match)); `environment.intensity` then scales the match")
            .flag = "--match";
        s.number("matchHalfLife", &D::Background::matchHalfLife, 1e-3, 1e4,
                 "How fast the automatic match follows a video, up and down", "s");
        s.choice("camera", &D::Background::camera,
                 std::vector<std::pair<std::string, std::string>>{{"original", "original"},
                                                                  {"undistorted", "undistorted"}},
                 "With a distorted calibration: `original` renders into the plate's own camera (the object "
                 "and its shadow distorted, every other pixel the plate's own); `undistorted` undistorts the "
                 "plate ([ar.md](ar.md#the-original-camera))")
            .flag = "--plate-camera";
        s.boolean("matchColor", &D::Background::matchColor,
                  "The plate's white balance and saturation on the object (with `match auto`; "
                  "[ar.md](ar.md#the-plates-look))")
            .flag = "--match-color";
        s.boolean("matchBlur", &D::Background::matchBlur,
                  "The plate's blur, measured at its edges, on the object")
            .flag = "--match-blur";
        s.boolean("matchNoise", &D::Background::matchNoise,
                  "The plate's sensor noise, by brightness and channel, on the object")
            .flag = "--match-noise";
        s.choice(
             "composite", &D::Background::composite,
             std::vector<std::pair<std::string, std::string>>{
                 {"auto", "auto"}, {"gpu", "gpu"}, {"cpu", "cpu"}},
             "Where the picture is composited over the plate for a PNG or a video: `gpu`, `cpu` (the "
             "reference, always used for EXR and --passes), or `auto`: the GPU unless the GL renderer is a "
             "software rasteriser, where the CPU's filters are faster "
             "([ar.md](ar.md#where-the-composite-runs))")
            .flag = "--composite-device";
        s.child("board", &D::Background::board, board);
        s.example = R"("background": {"file": "clip.mp4", "intrinsics": "camera.yml", "match": "auto",
               "board": {"chessboard": "9x6", "square": 0.025}})";
        return s;
    }();
    return schema;
}

const Schema<D::Ground>& groundSchema() {
    static const Schema<D::Ground> schema = [] {
        Schema<D::Ground> s(
            "A receiver under the model: a horizontal square, lit and shadowed like the model, with its own "
            "material. Present: on (`--ground on|off` overrides).");
        s.onPresent([](D::Ground& g) { g.enabled = true; });
        s.path("proxy", &D::Ground::proxy,
               "A mesh (OBJ, glTF) of the real surroundings in world metres (a table, a wall, steps) instead "
               "of the plane: it receives the shadows and the contact AO at its vertices; `height` and "
               "`size` are then unused");
        s.custom(
            "catcher", "bool",
            "A shadow catcher: not drawn; the plate behind it is multiplied by the share of light the model "
            "leaves it ([ar.md](ar.md)); absent: one when there is a background",
            [](D::Ground& g, const Value& v) {
                if (!std::holds_alternative<bool>(v)) throw Invalid("must be true or false");
                g.catcher = std::get<bool>(v);
            },
            [](const D::Ground& g) {
                return g.catcher ? std::string(*g.catcher ? "true" : "false") : std::string("auto");
            });
        s.boolean("enabled", &D::Ground::enabled, "The ground on").flag = "--ground";
        auto& sky =
            s.boolean("environmentShadow", &D::Ground::environmentShadow,
                      "The model's occlusion of the ground weighed by the environment's light in each "
                      "direction (it takes more where it hides a brighter sky; "
                      "[ar.md](ar.md#shadows-from-the-whole-sky)); off: uniform");
        sky.flag = "--environment-shadow", sky.control = "ground.sky";
        auto& light =
            s.boolean("lightsObject", &D::Ground::lightsObject,
                      "The model sees the ground below its horizon, not the probe's lower hemisphere: "
                      "a uniform ground of the ground's albedo (a catcher's estimated from the probe), "
                      "less what the model's shadow takes from it "
                      "([ar.md](ar.md#the-grounds-light-onto-the-object)); off: the probe as it is");
        light.flag = "--ground-light", light.control = "ground.light";
        s.autoNumber("height", &D::Ground::height, -1e6, 1e6, "World Y; auto: the model's lowest point",
                     "must be a number or \"auto\"", "m");
        s.number("size", &D::Ground::size, 0, 1e6,
                 "Side, centred under the model; 0: eight times the model's bounding radius", "m");
        s.vec3("baseColor", &D::Ground::baseColor, "Albedo (linear RGB)", "", true);
        s.number("metallic", &D::Ground::metallic, 0, 1, "Metallic");
        s.number("roughness", &D::Ground::roughness, 0, 1, "Perceptual roughness");
        s.number("reflectance", &D::Ground::reflectance, 0, 1, "Dielectric reflectance");
        return s;
    }();
    return schema;
}

const Schema<D::Animation>& animationSchema() {
    static const Schema<D::Animation> schema = [] {
        Schema<D::Animation> s(
            "A procedural deformation of the model, so that the occlusion can be seen following the motion. "
            "`arlight render` writes `frames` images, `OUT_0000.png`, `OUT_0001.png`, ...");
        s.choice("deform", &D::Animation::deform,
                 std::vector<std::pair<std::string, DeformKind>>{
                     {"none", DeformKind::None}, {"twist", DeformKind::Twist}, {"bend", DeformKind::Bend}},
                 "`twist`: rotation about +Y through the model's centre growing linearly with height; "
                 "`bend`: the model bent in its XY plane along a circular arc");
        s.number("amount", &D::Animation::amountDegrees, -720, 720,
                 "Peak angle: the twist from bottom to top, or the turn of the top relative to the bottom",
                 "deg");
        s.number("period", &D::Animation::period, 1e-3, 1e6,
                 "Per cycle; the angle is `amount * sin(2 pi t / period)`", "s");
        s.integer("frames", &D::Animation::frames, 1, 100000, "Frames rendered; frame k is at time k / fps")
            .flag = "--frames";
        s.number("fps", &D::Animation::fps, 1e-3, 1e4, "Frames per second of the animation's time").flag =
            "--fps";
        s.example = R"("animation": {"deform": "twist", "amount": 70, "period": 2, "frames": 60, "fps": 30})";
        return s;
    }();
    return schema;
}

// The sections in the scene file's order, each with its schema and the member it fills.
template <class Fn>
void forEachSection(Fn&& fn) {
    fn("environment", environmentSchema(), &D::environment);
    fn("model", modelSchema(), &D::model);
    fn("material", materialSchema(), &D::material);
    fn("camera", cameraSchema(), &D::camera);
    fn("output", outputSchema(), &D::output);
    fn("sh", shSchema(), &D::sh);
    fn("specular", specularSchema(), &D::specular);
    fn("shadows", shadowSchema(), &D::shadows);
    fn("ground", groundSchema(), &D::ground);
    fn("ao", aoSchema(), &D::ao);
    fn("post", post::postSchema(), &D::post);
    fn("animation", animationSchema(), &D::animation);
    fn("background", backgroundSchema(), &D::background);
}

}  // namespace

std::vector<settings::Section> sceneSections(SceneDesc& desc) {
    std::vector<settings::Section> out;
    forEachSection([&](const char* name, const auto& schema, auto member) {
        out.push_back({name, schema.bind(desc.*member)});
    });
    return out;
}

void setSceneValue(SceneDesc& desc, const std::string& key, const std::string& text,
                   const std::string& origin) {
    const std::size_t dot = key.find('.');
    for (const settings::Section& s : sceneSections(desc))
        if (dot != std::string::npos && s.name == key.substr(0, dot)) {
            try {
                settings::setFromText(s.bound, key.substr(dot + 1), text);
                return;
            } catch (const Invalid& e) {
                fail(origin, e.what());
            }
        }
    fail(origin, "'" + key + "' is not a scene setting");
}

std::string sceneReference() {
    std::vector<std::pair<std::string, const settings::SchemaBase*>> sections;
    forEachSection([&](const char* name, const auto& schema, auto) { sections.emplace_back(name, &schema); });
    return settings::markdownReference(sections);
}

SceneDesc parseScene(const std::string& text, const std::string& origin, const fs::path& base) {
    SceneDesc s;
    s.present = io::readSettingsJson(text, origin, base, sceneSections(s));
    return s;
}

SceneDesc readSceneFile(const fs::path& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) fail(path.string(), "no such file");
    std::ifstream in(path);
    if (!in) fail(path.string(), "cannot open for reading");
    std::stringstream ss;
    ss << in.rdbuf();
    return parseScene(ss.str(), path.string(), path.parent_path());
}

void useModelInShippedScene(SceneDesc& desc, const std::filesystem::path& model) {
    desc.model.file = model;
    desc.material.enabled = false;
    if (io::isGltfFile(model)) desc.model.fit = false;
}

}  // namespace arlight::render
