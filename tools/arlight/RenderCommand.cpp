#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "Commands.h"
#include "Progress.h"
#include "SceneSources.h"
#include "arlight/capture/Calibration.h"
#include "arlight/capture/Video.h"
#include "arlight/core/Assets.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/gpu/Context.h"
#include "arlight/io/ImageIO.h"
#include "arlight/io/SceneFile.h"
#include "arlight/render/Scene.h"
#include "arlight/sh/Lights.h"

namespace arlight::tool {
namespace fs = std::filesystem;

namespace {
struct RenderOptions {
    std::string scene, output = "arlight-demo.png", env, model;
    int width = 0, height = 0;
    float exposure = 0.0f;
    bool exposureSet = false;
    std::string lights, ao, aoMethod, aoShadow, aoDevice, aoSide, aoBlend;
    int aoPasses = 0, frames = 0, shadows = -1;
    std::string ground, envSequence, envVideo, ball, background, intrinsics, demo, passes, match, chessboard,
        aruco, charuco;
    double square = 0.0, markerLength = 0.0;
    float intensity = 0.0f;
    float smoothing = -1.0f;
    std::string post, op, key, white, bloom, glare;
    float aoOpening = 0.0f, fps = 0.0f;
};

// Frame k of a sequence: "out.png" -> "out_0007.png".
fs::path framePath(const fs::path& out, int k) {
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, "_%04d", k);
    return out.parent_path() / (out.stem().string() + suffix + out.extension().string());
}
}  // namespace

Action addRenderCommand(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand("render",
                                       "Render a scene: the object lit by the environment, in front of it.\n"
                                       "With no scene file, renders the shipped demo scene.");
    auto* sceneOpt = cmd->add_option("scene", o->scene,
                                     "Scene file (JSON, see docs/scene-format.md); default: the demo scene");
    cmd->add_option("--demo", o->demo,
                    "A shipped demo scene instead of a file: demo (Suzanne in the park), ar (the bunny on a "
                    "table in a\n"
                    "photograph, with its shadows), shadows, twist, dazzle")
        ->check(CLI::IsMember({"demo", "ar", "shadows", "twist", "dazzle"}))
        ->excludes(sceneOpt);
    cmd->add_option("-o,--output", o->output,
                    "Output: .png (exposed, sRGB 8-bit) or .exr (linear HDR, half); a sequence is numbered\n"
                    "(OUT_0000.png, ...), or one video: .mp4, .m4v, .mov, .mkv (MPEG-4), .avi (Motion JPEG)")
        ->capture_default_str();
    cmd->add_option("--width", o->width, "Frame width in pixels (overrides the scene)")
        ->check(CLI::Range(1, 16384));
    cmd->add_option("--height", o->height, "Frame height in pixels (overrides the scene)")
        ->check(CLI::Range(1, 16384));
    cmd->add_option("--env", o->env,
                    "Environment file (overrides the scene): EXR, HDR, PNG, JPEG; {face} for six faces");
    cmd->add_option("--model", o->model, "Model file (overrides the scene): OBJ, glTF, GLB");
    cmd->add_option("--exposure", o->exposure,
                    "Exposure in EV added before display encoding (overrides the scene)")
        ->each([o](const std::string&) { o->exposureSet = true; });
    cmd->add_option("--background", o->background,
                    "AR: a photograph (PNG, JPEG, EXR, HDR) or a video (one plate per frame) behind the "
                    "object; the frame takes its size,\n"
                    "a shadow-catching ground goes under the object, the post chain is off unless --post on");
    cmd->add_option("--intrinsics", o->intrinsics,
                    "AR: the plate's camera, an OpenCV calibration (camera_matrix, distortion_coefficients,\n"
                    "image_width, image_height; YAML or XML); a distorted plate is undistorted");
    cmd->add_option(
           "--match", o->match,
           "AR: the probe's intensity matched to the plate's exposure, auto or off (render/PlateMatch.h);\n"
           "--intensity then scales the match")
        ->check(CLI::IsMember({"auto", "off"}));
    cmd->add_option("--intensity", o->intensity, "Scale of the environment's radiance (overrides the scene)")
        ->check(CLI::Range(1e-9f, 1e9f));
    auto* board = cmd->add_option(
        "--chessboard", o->chessboard,
        "AR: the camera's pose from a chessboard in the plate (every frame of a video):\n"
        "COLSxROWS inner corners; the board is the ground, the model stands on it at model.position");
    cmd->add_option("--square", o->square, "AR: the chessboard's square side, metres")
        ->check(CLI::PositiveNumber);
    cmd->add_option(
        "--aruco", o->aruco,
        "AR: the camera's pose from an ArUco marker in the plate: its dictionary (DICT_4X4_50, ...);\n"
        "with --charuco, the board's dictionary");
    cmd->add_option("--marker-length", o->markerLength, "AR: the marker's side, metres")
        ->check(CLI::PositiveNumber);
    cmd->add_option(
           "--charuco", o->charuco,
           "AR: the camera's pose from a ChArUco board of COLSxROWS squares (--square, --marker-length)")
        ->excludes(board);
    cmd->add_option(
        "--passes", o->passes,
        "AR: also write a compositor's layers: to a folder, object.exr (premultiplied RGBA), shadow.exr\n"
        "(the catcher's ratio), depth.exr (metres along the view axis); to FILE.exr, one multi-layer EXR\n"
        "(RGBA the composite, object.RGBA, shadow.RGB, depth.Z); frames get _0000, ...");
    cmd->add_option("--env-sequence", o->envSequence,
                    "A probe per frame: a file pattern with one %d field (probes/frame_%04d.exr)");
    cmd->add_option("--env-video", o->envVideo,
                    "A video of a mirror ball: one environment per frame (unwrapped)");
    cmd->add_option("--ball", o->ball,
                    "The ball's outline in the video: CX,CY,R in pixels, or detect (in the first frame)");
    cmd->add_option("--smoothing", o->smoothing,
                    "Seconds: time constant of the SH smoothing over frames (0: off)")
        ->check(CLI::Range(0.0f, 1e4f));
    cmd->add_option("--lights", o->lights,
                    "Lights extracted from the probe: off, auto, or at most N (overrides the scene)");
    cmd->add_option("--shadows", o->shadows,
                    "How many of the lights cast shadows, 0 to 4 (overrides the scene)")
        ->check(CLI::Range(0, 4));
    cmd->add_option("--ground", o->ground,
                    "A ground receiver under the model, on or off (overrides the scene)")
        ->check(CLI::IsMember({"on", "off"}));
    cmd->add_option("--ao", o->ao, "Ambient occlusion on or off (overrides the scene)")
        ->check(CLI::IsMember({"on", "off"}));
    cmd->add_option("--ao-method", o->aoMethod, "AO method: pairs (O(n^2)) or tree (O(n log n))")
        ->check(CLI::IsMember({"pairs", "tree"}));
    cmd->add_option("--ao-passes", o->aoPasses, "AO passes: 1, 2 or 3")->check(CLI::Range(1, 3));
    cmd->add_option("--ao-shadow", o->aoShadow,
                    "AO shadow term: bunnell, disc or triangle (exact near the receiver)")
        ->check(CLI::IsMember({"bunnell", "disc", "triangle"}));
    cmd->add_option("--ao-blend", o->aoBlend,
                    "Blend of the last two AO passes: last, average, weighted, minmax")
        ->check(CLI::IsMember({"last", "average", "weighted", "minmax"}));
    cmd->add_option("--ao-side", o->aoSide,
                    "Which face of a surfel blocks light: back (closed meshes) or front (open surfaces)")
        ->check(CLI::IsMember({"back", "front"}));
    cmd->add_option("--ao-opening", o->aoOpening,
                    "AO tree: use a node whole beyond this many of its radii (> 1)")
        ->check(CLI::Range(1.01f, 1e6f));
    cmd->add_option("--ao-device", o->aoDevice,
                    "Where AO is computed: auto (the GPU unless GL is a software rasteriser), gpu or cpu")
        ->check(CLI::IsMember({"auto", "gpu", "cpu"}));
    cmd->add_option("--post", o->post, "The post chain (exposure, bloom, glare, tone curve) on or off")
        ->check(CLI::IsMember({"on", "off"}));
    cmd->add_option("--operator", o->op, "Tone curve: reinhard, aces, neutral or linear")
        ->check(CLI::IsMember({"reinhard", "aces", "neutral", "linear"}));
    cmd->add_option("--key", o->key, "Reinhard's key (the metered log-average maps to it), or auto");
    cmd->add_option("--white", o->white, "White point in exposed units, or auto");
    cmd->add_option("--bloom", o->bloom, "Bloom: off, paper or modern")
        ->check(CLI::IsMember({"off", "paper", "modern"}));
    cmd->add_option("--glare", o->glare, "Glare streaks: off, cross, snow or sunny")
        ->check(CLI::IsMember({"off", "cross", "snow", "sunny"}));
    cmd->add_option("--frames", o->frames,
                    "Render N frames of the scene's animation: OUT_0000.png, OUT_0001.png, ...")
        ->check(CLI::Range(1, 100000));
    cmd->add_option("--fps", o->fps, "Frames per second of the animation time (overrides the scene)")
        ->check(CLI::Range(1e-3f, 1e4f));
    return [o]() {
        const fs::path scenePath =
            !o->scene.empty()
                ? fs::path(o->scene)
                : assetDirectory() / "scenes" / ((o->demo.empty() ? std::string("demo") : o->demo) + ".json");
        io::SceneDesc desc = io::readSceneFile(scenePath);
        if (!o->env.empty()) desc.environment.file = o->env;
        if (!o->model.empty()) desc.model.file = o->model;
        if (o->width) desc.output.width = o->width;
        if (o->height) desc.output.height = o->height;
        if (o->exposureSet) desc.output.exposure = o->exposure;
        if (!o->lights.empty()) {
            sh::parseLights(o->lights);  // validated here, so the error names the option
            desc.environment.lights = o->lights;
        }
        if (o->shadows >= 0) desc.shadows.lights = o->shadows;
        if (!o->background.empty()) desc.background.file = o->background;
        if (!o->intrinsics.empty()) desc.background.intrinsics = o->intrinsics;
        if (!o->match.empty()) desc.background.match = o->match;
        if (o->intensity > 0.0f) desc.environment.intensity = o->intensity;
        if (!o->chessboard.empty() || !o->aruco.empty() || !o->charuco.empty()) {
            desc.background.board = {};
            desc.background.board.chessboard = o->chessboard, desc.background.board.aruco = o->aruco,
            desc.background.board.charuco = o->charuco;
            desc.background.board.square = static_cast<float>(o->square),
            desc.background.board.markerLength = static_cast<float>(o->markerLength);
        }
        // The plate is display-referred: no tone curve or metering over it unless asked for.
        if (!desc.background.file.empty() && o->post.empty() && !desc.post.present) desc.post.enabled = false;
        if (!o->envSequence.empty()) desc.environment.sequence = o->envSequence;
        if (!o->envVideo.empty()) desc.environment.video = o->envVideo;
        if (!o->ball.empty()) desc.environment.ball = o->ball;
        if (o->smoothing >= 0.0f) desc.environment.smoothing = o->smoothing;
        if (!o->ground.empty()) desc.ground.enabled = o->ground == "on";
        if (!o->ao.empty()) desc.ao.enabled = o->ao == "on";
        if (!o->aoMethod.empty()) desc.ao.method = o->aoMethod;
        if (o->aoPasses) desc.ao.passes = o->aoPasses;
        if (!o->aoShadow.empty()) desc.ao.shadow = o->aoShadow;
        if (!o->aoBlend.empty()) desc.ao.blend = o->aoBlend;
        if (!o->aoSide.empty()) desc.ao.side = o->aoSide;
        if (o->aoOpening > 0) desc.ao.opening = o->aoOpening;
        if (!o->aoDevice.empty()) desc.ao.device = o->aoDevice;
        if (o->frames) desc.animation.frames = o->frames;
        if (!o->post.empty()) desc.post.enabled = o->post == "on";
        if (!o->op.empty()) desc.post.op = o->op;
        if (!o->key.empty()) desc.post.key = o->key;
        if (!o->white.empty()) desc.post.white = o->white;
        if (!o->bloom.empty()) desc.post.bloom = o->bloom;
        if (!o->glare.empty()) desc.post.glare = o->glare;
        for (const std::string* v : {&desc.post.key, &desc.post.white}) {
            if (*v == "auto") continue;
            char* end = nullptr;
            const float f = std::strtof(v->c_str(), &end);
            if (end == v->c_str() || *end != '\0' || !(f > 0.0f) || !std::isfinite(f))
                fail(v == &desc.post.key ? "--key" : "--white",
                     "expected auto or a positive number, got '" + *v + "'");
        }
        if (o->fps > 0) desc.animation.fps = o->fps;
        if (!o->passes.empty() &&
            (!fs::is_directory(fs::path(o->passes).has_parent_path() ? fs::path(o->passes).parent_path()
                                                                     : fs::path("."))))
            fail(o->passes, "cannot write: its parent folder does not exist");
        const fs::path out = o->output;
        const std::string ext = out.extension().string();
        const bool video = capture::isVideoFile(out);
        if (ext != ".png" && ext != ".exr" && !video)
            fail(out.string(), "output must be .png, .exr or a video (.mp4, .m4v, .mov, .mkv, .avi)");
        const fs::path outDir = out.has_parent_path() ? out.parent_path() : fs::path(".");
        if (!fs::is_directory(outDir))
            fail(out.string(), "cannot write: folder '" + outDir.string() + "' does not exist");

        SceneSources sources(desc, o->frames, o->fps > 0);
        render::Scene scene = sources.load(desc);

        auto context = gpu::HeadlessContext::create(false);
        log::info("rendering " + std::to_string(scene.width) + "x" + std::to_string(scene.height) + " on " +
                  context->renderer() + " (EGL " + context->platform() + ")");
        render::Renderer renderer;
        render::applyScene(renderer, scene);
        std::unique_ptr<capture::VideoWriter> writer;
        if (video) writer = std::make_unique<capture::VideoWriter>(out, scene.width, scene.height, scene.fps);
        Progress progress(scene.frames, "frames");
        const float dt = 1.0f / scene.fps;
        for (int k = 0; k < scene.frames; ++k) {
            render::applyFrame(renderer, scene, k);
            if (k > 0 && !sources.advance(renderer, scene, k)) break;
            sources.match(renderer, scene, k, k == 0 ? -1.0f : dt);
            // Eye adaptation runs over a sequence; a single frame uses its own exposure.
            renderer.render(scene.camera, k == 0 ? -1.0f : dt);
            if (writer) {
                writer->write(renderer.readDisplay(scene.exposure));
            } else {
                const fs::path path = scene.frames > 1 ? framePath(out, k) : out;
                if (ext == ".exr") {
                    io::writeImage(path, renderer.readHdr(), io::ExrPixelType::Half);
                } else {
                    io::writePngRgba8(path, scene.width, scene.height, renderer.readDisplay(scene.exposure));
                }
                progress.print(fs::absolute(path).string());
            }
            if (!o->passes.empty()) {
                const render::ArPasses layers = renderer.renderPasses(scene.camera);
                ImageRGBA depth(layers.depth.width(), layers.depth.height());
                for (std::size_t i = 0; i < depth.size(); ++i)
                    depth.data()[i] = glm::vec4(glm::vec3(layers.depth.data()[i]), 1.0f);
                const fs::path passes = o->passes;
                if (passes.extension() == ".exr") {
                    // One multi-layer file: the composite as the default layer, then the compositor's layers.
                    const ImageRGBA composite = renderer.readHdr();
                    const io::ExrLayer all[] = {
                        {"", &composite, {"R", "G", "B", "A"}, io::ExrPixelType::Half},
                        {"object", &layers.object, {"R", "G", "B", "A"}, io::ExrPixelType::Half},
                        {"shadow", &layers.shadow, {"R", "G", "B"}, io::ExrPixelType::Half},
                        {"depth", &depth, {"Z"}, io::ExrPixelType::Float}};
                    io::writeExrLayers(scene.frames > 1 ? framePath(passes, k) : passes, all);
                } else {
                    fs::create_directories(passes);
                    const std::string suffix =
                        scene.frames > 1 ? framePath(fs::path("x"), k).string().substr(1) : std::string();
                    io::writeImage(passes / ("object" + suffix + ".exr"), layers.object,
                                   io::ExrPixelType::Half);
                    io::writeImage(passes / ("shadow" + suffix + ".exr"), layers.shadow,
                                   io::ExrPixelType::Half);
                    io::writeImage(passes / ("depth" + suffix + ".exr"), depth, io::ExrPixelType::Float);
                }
            }
            progress.step();
        }
        if (writer) {
            writer->close();
            progress.print(fs::absolute(out).string());
        }
        return 0;
    };
}

}  // namespace arlight::tool
