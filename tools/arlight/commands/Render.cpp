#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../Commands.h"
#include "../Progress.h"
#include "../SettingFlags.h"
#include "arlight/capture/Calibration.h"
#include "arlight/capture/Lens.h"
#include "arlight/capture/Pose.h"
#include "arlight/capture/Video.h"
#include "arlight/core/Assets.h"
#include "arlight/core/AtomicFile.h"
#include "arlight/core/Color.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/gpu/Context.h"
#include "arlight/io/ImageIO.h"
#include "arlight/render/Scene.h"
#include "arlight/sh/Lights.h"
#include "arlight/sources/SceneSources.h"

namespace arlight::tool {
namespace fs = std::filesystem;

namespace {
struct RenderOptions {
    std::string scene, output = "arlight-demo.png", demo, passes, chessboard, aruco, charuco, orbit;
    double square = 0.0, markerLength = 0.0;
    bool json = false;
    SettingFlags flags;  // every scene setting with a flag (--env, --bloom, --ao-passes, ...)
};

// Frame k of a sequence: "out.png" -> "out_0007.png".
fs::path framePath(const fs::path& out, int k) {
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, "_%04d", k);
    return out.parent_path() / (out.stem().string() + suffix + out.extension().string());
}
// The one-line AR command (a board given by flags over a shipped scene): unless --scale or --position say
// otherwise, the model stands in the middle of the board, its largest side half the board's shorter side;
// --scale sets that side in metres (the model is fitted, whatever its file's unit, unless --fit says
// otherwise), and the probe is matched to the photograph (--match auto).
void standOnBoard(const RenderOptions& o, render::SceneDesc& desc) {
    constexpr double kShareOfBoard = 0.5;
    const render::SceneDesc::Background::Board& b = desc.background.board;
    const capture::BoardTarget target =
        capture::parseBoardTarget(b.chessboard, b.square, b.aruco, b.markerLength, b.charuco);
    if (!o.flags.given("--fit")) desc.model.fit = true;
    if (!o.flags.given("--scale")) {
        const glm::dvec2 extent = capture::boardExtent(target);
        desc.model.scale = static_cast<float>(kShareOfBoard * std::min(extent.x, extent.y));
    }
    if (!o.flags.given("--position")) desc.model.position = glm::vec3(capture::boardCentre(target));
    // The probe's intensity and colour matched to the photograph, unless --match says otherwise.
    if (!o.flags.given("--match")) desc.background.match = "auto";
}

// The scene the options describe: the file or demo, the flags over it.
render::SceneDesc describe(const RenderOptions& o) {
    const fs::path scenePath =
        !o.scene.empty()
            ? fs::path(o.scene)
            : assetDirectory() / "scenes" / ((o.demo.empty() ? std::string("street") : o.demo) + ".json");
    render::SceneDesc desc = render::readSceneFile(scenePath);
    o.flags.apply(render::sceneSections(desc));
    // A model brought into a demo keeps its own materials (and a glTF its size), unless --material (--fit)
    // says otherwise.
    if (o.scene.empty() && o.flags.given("--model")) {
        const render::SceneDesc::Material asked = desc.material;
        const bool fit = desc.model.fit;
        render::useModelInShippedScene(desc, desc.model.file);
        if (o.flags.given("--material")) desc.material = asked;
        if (o.flags.given("--fit")) desc.model.fit = fit;
    }
    if (!o.orbit.empty()) {
        // Three comma-separated values, each checked as its own scene key.
        const std::size_t a = o.orbit.find(','), b = a == std::string::npos ? a : o.orbit.find(',', a + 1);
        if (b == std::string::npos || o.orbit.find(',', b + 1) != std::string::npos)
            throw Error("--orbit: expected YAW,PITCH,DIST, got '" + o.orbit + "'");
        render::setSceneValue(desc, "camera.yaw", o.orbit.substr(0, a), "--orbit (yaw)");
        render::setSceneValue(desc, "camera.pitch", o.orbit.substr(a + 1, b - a - 1), "--orbit (pitch)");
        render::setSceneValue(desc, "camera.distance", o.orbit.substr(b + 1), "--orbit (distance)");
    }
    if (!o.chessboard.empty() || !o.aruco.empty() || !o.charuco.empty()) {
        desc.background.board = {};
        desc.background.board.chessboard = o.chessboard, desc.background.board.aruco = o.aruco,
        desc.background.board.charuco = o.charuco;
        desc.background.board.square = static_cast<float>(o.square),
        desc.background.board.markerLength = static_cast<float>(o.markerLength);
        if (o.scene.empty()) standOnBoard(o, desc);
    }
    // The plate is display-referred: no tone curve or metering over it unless asked for.
    if (!desc.background.file.empty() && !o.flags.given("--post") && !desc.has("post"))
        desc.post.enabled = false;
    return desc;
}

// Checks the outputs can be written before anything is rendered.
void checkOutputs(const RenderOptions& o) {
    const fs::path passes = o.passes, out = o.output;
    if (!passes.empty() && !fs::is_directory(passes.has_parent_path() ? passes.parent_path() : fs::path(".")))
        fail(o.passes, "cannot write: its parent folder does not exist");
    // A folder of passes, or one multi-layer .exr: either must be what the path already is, if anything.
    std::error_code ec;
    if (!passes.empty() && passes.extension() == ".exr" && fs::is_directory(passes, ec))
        fail(o.passes, "cannot write: it is a folder");
    if (!passes.empty() && passes.extension() != ".exr" && fs::exists(passes, ec) &&
        !fs::is_directory(passes, ec))
        fail(o.passes,
             "cannot write the passes there: it is a file, not a folder (name a folder, or a .exr)");
    const std::string ext = out.extension().string();
    if (ext != ".png" && ext != ".exr" && !capture::isVideoFile(out))
        fail(out.string(), "output must be .png, .exr or a video (.mp4, .m4v, .mov, .mkv, .avi)");
    const fs::path outDir = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!fs::is_directory(outDir))
        fail(out.string(), "cannot write: folder '" + outDir.string() + "' does not exist");
}

// The compositor's layers of frame k, in the output's geometry: one multi-layer EXR (with the composite), or
// object/shadow/depth.exr in a folder. Returns the files written.
std::vector<fs::path> writePasses(const render::ArPasses& rendered, const ImageRGBA& composite,
                                  const capture::LensMap* lens, const render::Scene& scene,
                                  const fs::path& passes, int k) {
    render::ArPasses layers;
    if (lens) {
        layers.object = capture::redistort(rendered.object, *lens, glm::vec4(0.0f));
        layers.shadow = capture::redistort(rendered.shadow, *lens, glm::vec4(1.0f));
        layers.depth = capture::redistortNearest(rendered.depth, *lens, 1e10f);
    }
    const render::ArPasses& l = lens ? layers : rendered;
    ImageRGBA depth(l.depth.width(), l.depth.height());
    for (std::size_t i = 0; i < depth.size(); ++i)
        depth.data()[i] = glm::vec4(glm::vec3(l.depth.data()[i]), 1.0f);
    if (passes.extension() == ".exr") {
        // One multi-layer file: the composite as the default layer, then the compositor's layers.
        const io::ExrLayer all[] = {{"", &composite, {"R", "G", "B", "A"}, io::ExrPixelType::Half},
                                    {"object", &l.object, {"R", "G", "B", "A"}, io::ExrPixelType::Half},
                                    {"shadow", &l.shadow, {"R", "G", "B"}, io::ExrPixelType::Half},
                                    {"depth", &depth, {"Z"}, io::ExrPixelType::Float}};
        const fs::path file = scene.frames > 1 ? framePath(passes, k) : passes;
        io::writeExrLayers(file, all);
        return {file};
    }
    fs::create_directories(passes);
    const std::string suffix =
        scene.frames > 1 ? framePath(fs::path("x"), k).string().substr(1) : std::string();
    const std::vector<fs::path> files{passes / ("object" + suffix + ".exr"),
                                      passes / ("shadow" + suffix + ".exr"),
                                      passes / ("depth" + suffix + ".exr")};
    io::writeImage(files[0], l.object, io::ExrPixelType::Half);
    io::writeImage(files[1], l.shadow, io::ExrPixelType::Half);
    io::writeImage(files[2], depth, io::ExrPixelType::Float);
    return files;
}

// One frame's picture in the output's geometry: linear, or (the AR picture composited on the GPU) only
// as 8-bit sRGB; and the layers it was made of (with --passes).
struct FramePicture {
    const ImageRGBA* image = nullptr;  // the sources' composite, or `owned`
    ImageRGBA owned;
    const std::vector<unsigned char>* bytes = nullptr;  // the GPU composite, when it made the picture
    render::ArPasses layers;
    // The picture as 8-bit sRGB RGBA (encoded into `scratch` unless the GPU made it so).
    const std::vector<unsigned char>& encoded(std::vector<unsigned char>& scratch) const {
        if (bytes) return *bytes;
        scratch = io::encodeSrgb8(*image);
        return scratch;
    }
};

// Frame k: over a plate (without the post chain), the renderer's layers composited over the plate by the
// sources (the plate's look, its own camera): on the GPU for an 8-bit output, on the CPU (the reference)
// when the linear picture or the layers are written; else the renderer's frame, post chain included,
// warped into the plate's camera when it has a lens map.
void renderFrame(render::Renderer& renderer, const render::Scene& scene, sources::SceneSources& sources,
                 bool passes, bool hdr, bool gpuComposite, int k, float dt, FramePicture& out) {
    out.image = &out.owned;
    out.bytes = nullptr;
    const bool plate = scene.plate.has_value();
    if (plate && !scene.post) {
        renderer.projectSh(dt);
        renderer.computeAo();
        if (gpuComposite && !passes && !hdr) {
            renderer.drawLayers(scene.camera);
            out.image = nullptr;
            out.bytes = &sources.compositeOnGpu(renderer, std::exp2(scene.exposure), k);
            return;
        }
        out.layers = renderer.renderLayers(scene.camera, passes);
        out.image = &sources.composite(out.layers, std::exp2(scene.exposure), k);
        return;
    }
    renderer.render(scene.camera, dt);
    if (passes) out.layers = renderer.renderPasses(scene.camera);
    if (!plate) {
        if (hdr) out.owned = renderer.readHdr();
        return;
    }
    // A post chain over the plate: its display picture, in the plate's camera when it has a lens.
    const std::vector<unsigned char> bytes = renderer.readDisplay(scene.exposure);
    ImageRGBA display(renderer.width(), renderer.height());
    for (std::size_t i = 0; i < display.size(); ++i)
        display.data()[i] = glm::vec4(srgb8ToLinear(bytes[4 * i]), srgb8ToLinear(bytes[4 * i + 1]),
                                      srgb8ToLinear(bytes[4 * i + 2]), 1.0f);
    out.owned =
        sources.lens() ? capture::redistort(display, *sources.lens(), glm::vec4(0, 0, 0, 1)) : display;
}

// The frames of a sequence written so far: removed if the render fails part-way (a corrupt plate video, a
// probe missing from a sequence), so that a failed run leaves no sequence that looks complete.
class WrittenFrames {
  public:
    void add(const fs::path& p) { mPaths.push_back(p); }
    void keep() { mPaths.clear(); }
    ~WrittenFrames() {
        std::error_code ec;
        for (const fs::path& p : mPaths) fs::remove(p, ec);
    }

  private:
    std::vector<fs::path> mPaths;
};

nlohmann::json vec(const glm::vec3& v) {
    return {v.x, v.y, v.z};
}

// What a pipeline needs of frame k (--json): the camera, the pose found in the plate, the intensity match,
// and the files written.
nlohmann::ordered_json frameReport(const render::SceneDesc& desc, const render::Scene& scene,
                                   const sources::SceneSources& sources, int k,
                                   const std::vector<fs::path>& files) {
    nlohmann::ordered_json f;
    f["frame"] = k;
    f["time"] = static_cast<double>(k) / scene.fps;
    const render::Camera& c = scene.camera;
    f["camera"] = {{"position", vec(c.position)}, {"target", vec(c.target)}, {"up", vec(c.up)}};
    if (c.intrinsics)
        f["camera"]["intrinsics"] = {{"fx", c.intrinsics->fx},
                                     {"fy", c.intrinsics->fy},
                                     {"cx", c.intrinsics->cx},
                                     {"cy", c.intrinsics->cy}};
    else
        f["camera"]["fovYDegrees"] = c.fovY * 180.0 / 3.14159265358979323846;
    if (const std::optional<capture::Pose>& p = sources.pose()) {
        const glm::dmat3 r = p->rotation;
        f["pose"] = {
            {"found", true},
            {"target", p->target},
            {"reprojectionErrorPx", p->reprojectionError},
            {"points", p->points},
            {"rotation",
             {{r[0][0], r[1][0], r[2][0]}, {r[0][1], r[1][1], r[2][1]}, {r[0][2], r[1][2], r[2][2]}}},
            {"translation", {p->translation.x, p->translation.y, p->translation.z}}};
    } else if (desc.background.board.present()) {
        f["pose"] = {{"found", false}};
    }
    if (const auto& m = sources.matchReport())
        f["match"] = {{"measured", m->measured.factor},
                      {"applied", m->applied},
                      {"pixels", m->measured.samples},
                      {"spreadStops", m->measured.spread}};
    if (scene.plate) {
        const capture::PlateLook& look = sources.look();
        nlohmann::json noise = nlohmann::json::array();
        for (const glm::vec3& n : look.noise.sigma) noise.push_back(vec(n));
        f["look"] = {{"colorGains", vec(look.gains)},
                     {"saturation", look.saturation},
                     {"blurSigmaPx", look.blurSigma},
                     {"noiseSigma", noise}};
        if (const capture::LensMap* l = sources.lens())
            f["lens"] = {{"renderWidth", l->renderWidth},
                         {"renderHeight", l->renderHeight},
                         {"cx", l->cx},
                         {"cy", l->cy}};
    }
    nlohmann::json paths = nlohmann::json::array();
    for (const fs::path& file : files) paths.push_back(fs::absolute(file).string());
    f["outputs"] = paths;
    return f;
}

int runRender(const RenderOptions& o) {
    render::SceneDesc desc = describe(o);
    checkOutputs(o);
    std::vector<fs::path> inputs = desc.inputFiles();
    inputs.emplace_back(o.scene);
    refuseInputAsOutput(o.output, inputs);
    refuseInputAsOutput(o.passes, inputs);
    const fs::path out = o.output;
    sources::SceneSources sources(desc, o.flags.given("--frames") ? desc.animation.frames : 0,
                                  o.flags.given("--fps"));
    render::Scene scene = sources.load(desc);
    auto context = gpu::HeadlessContext::create(false);
    log::info("rendering " + std::to_string(scene.width) + "x" + std::to_string(scene.height) + " on " +
              context->renderer() + " (EGL " + context->platform() + ")");
    render::Renderer renderer;
    render::applyScene(renderer, scene);
    // Over a plate without the post chain the renderer draws only the layers (renderFrame), composited
    // on the GPU or the CPU (background.composite).
    sources.setLayersOnly(scene.plate.has_value() && !scene.post);
    const std::string& device = desc.background.composite;
    const bool gpuComposite = device == "gpu" || (device == "auto" && !gpu::softwareRenderer());
    if (scene.plate && !scene.post)
        log::info(std::string("the picture is composited over the plate on the ") +
                  (gpuComposite ? "GPU" : "CPU") + (device == "auto" ? " (background.composite auto)" : ""));
    const int outWidth = sources.lens() ? sources.lens()->width : scene.width;
    const int outHeight = sources.lens() ? sources.lens()->height : scene.height;
    std::unique_ptr<capture::VideoWriter> writer;
    if (capture::isVideoFile(out))
        writer = std::make_unique<capture::VideoWriter>(
            out, outWidth, outHeight, scene.fps,
            capture::VideoOptions{capture::parseVideoCodec(desc.output.videoCodec),
                                  desc.output.videoQuality});
    Progress progress(scene.frames, "frames");
    const float dt = 1.0f / scene.fps;
    WrittenFrames written;
    nlohmann::ordered_json report = {
        {"width", outWidth}, {"height", outHeight}, {"frames", nlohmann::json::array()}};
    FramePicture picture;
    std::vector<unsigned char> scratch;
    for (int k = 0; k < scene.frames; ++k) {
        std::vector<fs::path> files;
        render::applyFrame(renderer, scene, k);
        if (k > 0 && !sources.advance(renderer, scene, k)) break;
        sources.match(renderer, scene, k, k == 0 ? -1.0f : dt);
        // Eye adaptation runs over a sequence; a single frame uses its own exposure.
        renderFrame(renderer, scene, sources, !o.passes.empty(),
                    out.extension() == ".exr" || !o.passes.empty(), gpuComposite, k, k == 0 ? -1.0f : dt,
                    picture);
        // Without a plate the frame's exposure is applied at display encoding (the HDR output stays as is).
        const bool exposed = !scene.plate;
        if (writer) {
            writer->write(exposed ? renderer.readDisplay(scene.exposure) : picture.encoded(scratch));
        } else {
            const fs::path path = scene.frames > 1 ? framePath(out, k) : out;
            if (out.extension() == ".exr")
                io::writeImage(path, *picture.image, io::ExrPixelType::Half);
            else if (exposed)
                io::writePngRgba8(path, scene.width, scene.height, renderer.readDisplay(scene.exposure));
            else
                io::writePngRgba8(path, outWidth, outHeight, picture.encoded(scratch));
            written.add(path);
            files.push_back(path);
            if (!o.json) progress.print(fs::absolute(path).string());
        }
        if (!o.passes.empty())
            for (const fs::path& p :
                 writePasses(picture.layers, *picture.image, sources.lens(), scene, o.passes, k))
                written.add(p), files.push_back(p);
        if (o.json) report["frames"].push_back(frameReport(desc, scene, sources, k, files));
        progress.step();
    }
    written.keep();
    if (writer) {
        writer->close();
        if (!o.json) progress.print(fs::absolute(out).string());
        report["video"] = fs::absolute(out).string();
    }
    if (o.json) progress.print(report.dump(2));
    return 0;
}

}  // namespace

Action addRenderCommand(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd =
        app.add_subcommand("render",
                           "Render a scene: the object lit by the environment, in front of it.\n"
                           "With no scene file, renders the shipped AR demo (a bunny on a rooftop car park\n"
                           "photographed under the city probe, with its shadow).");
    auto* sceneOpt = cmd->add_option("scene", o->scene,
                                     "Scene file (JSON, see docs/scene-format.md); default: the street demo");
    cmd->add_option(
           "--demo", o->demo,
           "A shipped demo scene instead of a file: street (the default: the bunny standing on a "
           "rooftop car park\n"
           "in a photograph of the city probe), demo (Suzanne in the park), ar (the bunny on a table in a\n"
           "photograph, with its shadows), shadows, twist, dazzle")
        ->check(CLI::IsMember({"street", "demo", "ar", "shadows", "twist", "dazzle"}))
        ->excludes(sceneOpt);
    cmd->add_option("-o,--output", o->output,
                    "Output: .png (exposed, sRGB 8-bit) or .exr (linear HDR, half); a sequence is numbered\n"
                    "(OUT_0000.png, ...), or one video: .mp4, .m4v, .mov, .mkv (H.264, --video-quality), "
                    ".avi (Motion JPEG)")
        ->capture_default_str();
    auto* board = cmd->add_option(
        "--chessboard", o->chessboard,
        "AR: the camera's pose from a chessboard in the plate (every frame of a video):\n"
        "COLSxROWS inner corners; the board is the ground, the model stands on it at model.position\n"
        "(without a scene file: in the board's middle, half its shorter side across, unless --scale or\n"
        "--position)");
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
        "--orbit", o->orbit,
        "YAW,PITCH,DIST: the orbit camera around the model (camera.yaw, camera.pitch in degrees,\n"
        "camera.distance in metres; 0 frames the model)");
    cmd->add_option(
        "--passes", o->passes,
        "AR: also write a compositor's layers: to a folder, object.exr (premultiplied RGBA), shadow.exr\n"
        "(the catcher's ratio), depth.exr (metres along the view axis); to FILE.exr, one multi-layer EXR\n"
        "(RGBA the composite, object.RGBA, shadow.RGB, depth.Z); frames get _0000, ...");
    cmd->add_flag(
        "--json", o->json,
        "Print, instead of the paths, a JSON object: per frame the camera, the pose found in the plate,\n"
        "the intensity match (measured and applied) and the files written (docs/ar.md)");
    render::SceneDesc defaults;
    o->flags.add(cmd, render::sceneSections(defaults));
    return [o]() { return runRender(*o); };
}

}  // namespace arlight::tool
