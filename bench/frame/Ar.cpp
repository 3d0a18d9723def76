// `arlight bench ar`: the full AR frame of the shipped AR demo (the bunny on a table in a plate: the plate,
// the object with IBL and AO, the ground's shadows and contact AO, the post chain) at 1280x720 and
// 1920x1080, with each step's share; for a still object (AO and shadow maps kept) and a moving one
// (both redone every frame), measured in the same run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "BenchUtil.h"
#include "Benchmarks.h"
#include "arlight/capture/GpuPlateComposite.h"
#include "arlight/capture/Lens.h"
#include "arlight/capture/PlateLook.h"
#include "arlight/core/Assets.h"
#include "arlight/core/Parallel.h"
#include "arlight/gpu/Context.h"
#include "arlight/gpu/Gl.h"
#include "arlight/io/ImageIO.h"
#include "arlight/render/Scene.h"
#include "arlight/render/SceneFile.h"

namespace arlight::bench {
namespace fs = std::filesystem;

namespace {
// The plate resampled (bilinear) to w x h.
ImageRGBA resized(const ImageRGBA& src, int w, int h) {
    ImageRGBA out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float fx = std::clamp((x + 0.5f) * src.width() / w - 0.5f, 0.0f, src.width() - 1.0f);
            const float fy = std::clamp((y + 0.5f) * src.height() / h - 0.5f, 0.0f, src.height() - 1.0f);
            const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy),
                      x1 = std::min(x0 + 1, src.width() - 1), y1 = std::min(y0 + 1, src.height() - 1);
            const float ax = fx - x0, ay = fy - y0;
            out.at(x, y) = (1 - ay) * ((1 - ax) * src.at(x0, y0) + ax * src.at(x1, y0)) +
                           ay * ((1 - ax) * src.at(x0, y1) + ax * src.at(x1, y1));
        }
    return out;
}
// A layer as the renderer leaves it: an RGBA16F texture, row 0 at the bottom.
gpu::Texture layerTexture(const ImageRGBA& img) {
    std::vector<glm::vec4> flipped(img.size());
    for (int y = 0; y < img.height(); ++y)
        std::copy(&img.at(0, y), &img.at(0, y) + img.width(),
                  &flipped[static_cast<std::size_t>(img.height() - 1 - y) * img.width()]);
    gpu::Texture t = gpu::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(t.id(), 1, GL_RGBA16F, img.width(), img.height());
    glTextureSubImage2D(t.id(), 0, 0, 0, img.width(), img.height(), GL_RGBA, GL_FLOAT, flipped.data());
    return t;
}

}  // namespace

namespace {

// The table of `arlight bench ar`.
void printArTable(const gpu::HeadlessContext& context, const nlohmann::ordered_json& sizes) {
    std::printf(
        "arlight bench ar: the AR demo frame (plate, bunny with IBL and AO, ground shadows and contact AO, "
        "exposure + bloom + glare)\n");
    std::printf(
        "GL renderer %s, CPU threads %d; target on llvmpipe: 30 FPS at 1280x720 with everything on\n\n",
        context.renderer().c_str(), threadCount());
    std::printf(
        "  size         still ms   FPS   camera ms   FPS   moving ms   FPS  | SH ms  AO ms  maps ms  draw ms "
        " post "
        "ms  bake ms\n");
    for (const auto& s : sizes) {
        const auto& st = s["steps_ms"];
        std::printf(
            "  %4dx%-5d %9.1f %6.1f %10.1f %6.1f %10.1f %6.1f | %5.2f %6.1f %8.1f %8.1f %8.1f %8.1f\n",
            s["width"].get<int>(), s["height"].get<int>(), s["still_frame_ms"].get<double>(),
            s["still_fps"].get<double>(), s["camera_moving_frame_ms"].get<double>(),
            1000.0 / s["camera_moving_frame_ms"].get<double>(), s["moving_frame_ms"].get<double>(),
            s["moving_fps"].get<double>(), st["sh_projection"].get<double>(),
            st["ao_object_and_ground"].get<double>(), st["shadow_maps"].get<double>(),
            st["draw"].get<double>(), st["post"].get<double>(), st["ground_bake"].get<double>());
    }
    std::printf(
        "  (camera: the camera turns every frame, the scene is still; moving: the object moves, every step "
        "each frame. maps: a frame with the shadow maps redrawn, whose catcher looks them "
        "up per pixel, less a still one, whose catcher reads the shadows baked over the ground and whose "
        "object "
        "reads its own kept on screen; bake: once, on the first still frame, the ground's bake and the "
        "object's lookups kept)\n");
    std::printf(
        "\n  the still frame against the same frame at the scene's MSAA (the baseline, timed in the same "
        "run), "
        "each with its display pass and 8-bit read back (FXAA in it when the frame has one sample):\n");
    for (const auto& s : sizes) {
        const double a = s["still_frame_ms"].get<double>() + s["display_ms"].get<double>();
        const double b = s["msaa_still_frame_ms"].get<double>() + s["msaa_display_ms"].get<double>();
        std::printf("  %4dx%-5d today %.1f + %.1f ms; MSAA %.1f + %.1f ms; ratio %.2fx\n",
                    s["width"].get<int>(), s["height"].get<int>(), s["still_frame_ms"].get<double>(),
                    s["display_ms"].get<double>(), s["msaa_still_frame_ms"].get<double>(),
                    s["msaa_display_ms"].get<double>(), a / b);
    }
    std::printf(
        "\n  the light transport held against a path tracer (the object's occlusion and interreflection ray "
        "traced, its light onto the ground, the ground's occlusion weighed by the sky, the ground's light "
        "onto "
        "the object), against the frame without it (the surfels' occlusion alone), in the same run:\n");
    for (const auto& s : sizes) {
        const auto& t = s["light_transport"];
        std::printf(
            "  %4dx%-5d still %.1f ms against %.1f ms (%.2fx); moving %.1f ms against %.1f ms (%.2fx); "
            "lights %d "
            "against %d (the ground's light drops those below the horizon)\n",
            s["width"].get<int>(), s["height"].get<int>(), t["still_with_ms"].get<double>(),
            t["still_without_ms"].get<double>(), t["still_ratio"].get<double>(),
            t["moving_with_ms"].get<double>(), t["moving_without_ms"].get<double>(),
            t["moving_ratio"].get<double>(), t["lights_with"].get<int>(), t["lights_without"].get<int>());
    }
    std::printf("\n  the draw's passes (each fenced by glFinish):\n");
    for (const auto& s : sizes) {
        const auto& d = s["draw_passes_ms"];
        std::printf("  %4dx%-5d background %.1f ms, object and ground %.1f ms, MSAA resolve %.1f ms\n",
                    s["width"].get<int>(), s["height"].get<int>(), d["background"].get<double>(),
                    d["object_and_ground"].get<double>(), d["resolve"].get<double>());
    }
    std::printf(
        "\n  the AR output over the plate (post chain off, AO and shadow maps kept): the renderer's "
        "composite "
        "(before the plate's look), then the layers with the plate's look composited on the GPU (8-bit "
        "output) and on the CPU (EXR, --passes); the composite alone with a lens\n");
    for (const auto& s : sizes) {
        const auto& o = s["output"];
        std::printf(
            "  %4dx%-5d renderer %.1f ms; GPU composite %.1f ms (%.2fx); CPU composite %.1f ms (%.2fx); "
            "with a lens: GPU %.1f ms, CPU %.1f ms\n",
            s["width"].get<int>(), s["height"].get<int>(), o["renderer_composite_ms"].get<double>(),
            o["layers_and_plate_look_gpu_ms"].get<double>(), o["ratio"].get<double>(),
            o["layers_and_plate_look_cpu_ms"].get<double>(), o["cpu_ratio"].get<double>(),
            o["lens_composite_gpu_ms"].get<double>(), o["lens_composite_cpu_ms"].get<double>());
    }
}

}  // namespace

namespace {

// The AR output of one frame, as `arlight render` writes it over a plate (the post chain off, the AR
// default): before the plate's look and camera, the renderer's composite read as display bytes; now the
// object and shadow layers composited over the plate with the plate's look (blur, noise, colour) on the
// GPU, read as 8-bit (what a PNG or a video gets), or read back as linear layers, composited on the CPU and
// encoded (the reference; what `auto` picks on a software rasteriser). Then the composite alone with a lens
// map (a distorted camera: the layers rendered larger and warped), on the GPU and on the CPU. Measured in the
// same run, the three frames taken in turn (timeInterleavedMs); the ratio of each to the first.
nlohmann::ordered_json outputTimes(render::Renderer& r, const render::Scene& scene, int frames) {
    const capture::PlateLook look{glm::vec3(1.1f, 1.0f, 0.9f), 0.8f, capture::estimateBlur(*scene.plate),
                                  capture::estimateNoise(*scene.plate)};
    capture::GpuPlateComposite gpu;
    gpu.setPlate(*scene.plate);
    gpu.setLens(nullptr);
    const std::vector<std::function<void()>> paths = {
        [&] {
            r.render(scene.camera);
            (void)r.readDisplay(0.0f);
        },
        [&] {
            r.projectSh();
            r.computeAo();
            r.drawLayers(scene.camera);
            const render::LayerTextures t = r.layerTextures();
            (void)gpu.composite(t.object, t.shadow, t.width, t.height, look, 1.0f, 1);
        },
        [&] {
            r.projectSh();
            r.computeAo();
            const render::ArPasses layers = r.renderLayers(scene.camera, false);
            (void)io::encodeSrgb8(capture::compositeOverPlate(layers.object, layers.shadow, *scene.plate,
                                                              nullptr, look, 1.0f, 1));
        }};
    const std::vector<double> t = timeInterleavedMs(frames, paths);
    const double composite = t[0], onGpu = t[1], onCpu = t[2];
    // A lens: OpenCV's sample camera's distortion at this size; its layers, of the lens map's render
    // size, resampled from this frame's.
    const int w = scene.width, h = scene.height;
    const capture::Calibration cal{
        0.84 * w, 0.84 * w, 0.5 * w, 0.5 * h, w, h, {-0.27, -0.04, 0.0, 0.0, 0.24}};
    const capture::LensMap lens = capture::lensMap(cal);
    const render::ArPasses l = r.renderLayers(scene.camera, false);
    const ImageRGBA object = resized(l.object, lens.renderWidth, lens.renderHeight);
    const ImageRGBA shadow = resized(l.shadow, lens.renderWidth, lens.renderHeight);
    const gpu::Texture objectTex = layerTexture(object), shadowTex = layerTexture(shadow);
    gpu.setLens(&lens);
    const double lensGpu = timeMs(frames, [&] {
        (void)gpu.composite(objectTex.id(), shadowTex.id(), lens.renderWidth, lens.renderHeight, look, 1.0f,
                            1);
    });
    const double lensCpu = timeMs(frames, [&] {
        (void)capture::compositeOverPlate(object, shadow, *scene.plate, &lens, look, 1.0f, 1);
    });
    return {{"renderer_composite_ms", composite}, {"layers_and_plate_look_gpu_ms", onGpu},
            {"ratio", onGpu / composite},         {"layers_and_plate_look_cpu_ms", onCpu},
            {"cpu_ratio", onCpu / composite},     {"lens_composite_gpu_ms", lensGpu},
            {"lens_composite_cpu_ms", lensCpu}};
}

}  // namespace

namespace {

// The light transport held against a path tracer (the object's occlusion and interreflection ray traced,
// its light onto the ground, the ground's occlusion weighed by the sky, and the ground's light onto the
// object) against the frame without them (the surfels' occlusion alone): two renderers,
// each keeping its own AO, bounce and maps, their frames taken in turn; still (nothing recomputed) and
// moving (the AO, the bounce and the ground's rays redone every frame).
nlohmann::ordered_json lightTransportTimes(const render::Scene& scene, int frames, float dt) {
    render::Renderer off, on;
    render::applyScene(off, scene);
    render::applyScene(on, scene);
    render::AoOptions ao = scene.ao;
    ao.interreflection = 0;
    ao.rays = render::AoRays::Off;
    off.setAmbientOcclusion(ao);
    off.setGroundEnvironmentShadow(false);
    off.setGroundLightsObject(false);
    ao.interreflection = std::max(1, scene.ao.interreflection);
    ao.rays = scene.ao.rays;
    on.setAmbientOcclusion(ao);
    on.setGroundEnvironmentShadow(true);
    on.setGroundLightsObject(true);
    off.render(scene.camera, dt);
    on.render(scene.camera, dt);
    using Frame = std::function<void()>;
    const std::vector<double> still = timeInterleavedMs(
        frames,
        std::vector<Frame>{[&] { off.render(scene.camera, dt); }, [&] { on.render(scene.camera, dt); }});
    const auto moved = [&](render::Renderer& r) {
        r.updateMeshVertices(scene.mesh.positions, scene.mesh.normals);
        r.render(scene.camera, dt);
    };
    const std::vector<double> moving =
        timeInterleavedMs(frames, std::vector<Frame>{[&] { moved(off); }, [&] { moved(on); }});
    // With the ground's light onto the object, the lights below the horizon leave (the ground's light
    // replaces the probe's lower hemisphere): the frame without the transport draws more lights.
    return {{"lights_without", off.lights().size()}, {"lights_with", on.lights().size()},
            {"still_without_ms", still[0]},          {"still_with_ms", still[1]},
            {"still_ratio", still[1] / still[0]},    {"moving_without_ms", moving[0]},
            {"moving_with_ms", moving[1]},           {"moving_ratio", moving[1] / moving[0]}};
}

}  // namespace

namespace {

// The still frame (nothing recomputed) and its display pass with 8-bit read back, then the baseline in the
// same run: the same frame at the scene's MSAA (FXAA at one sample is `auto`'s choice on a software
// rasteriser), its display pass without FXAA.
nlohmann::ordered_json stillTimes(render::Renderer& r, const render::Scene& scene, int frames, float dt) {
    const double still = timeMs(frames, [&] { r.render(scene.camera, dt); });
    const double display = timeMs(frames, [&] { (void)r.readDisplay(0.0f); });
    r.setAntialiasing(render::Antialiasing::Msaa);
    const double stillMsaa = timeMs(frames, [&] { r.render(scene.camera, dt); });
    const double displayMsaa = timeMs(frames, [&] { (void)r.readDisplay(0.0f); });
    r.setAntialiasing(scene.antialias);
    r.render(scene.camera, dt);
    return {{"still_frame_ms", still},
            {"display_ms", display},
            {"msaa_still_frame_ms", stillMsaa},
            {"msaa_display_ms", displayMsaa}};
}

}  // namespace

namespace {

// Each step of the frame alone: the SH projection (a still frame skips it: the probe does not change), the
// AO of a moving mesh, the shadow maps, the still draw, the ground's bake, the post chain; and the draw's
// passes (each fenced by glFinish, one more frame).
nlohmann::ordered_json stepTimes(render::Renderer& r, const render::Scene& scene, int frames, float dt) {
    r.setShEveryFrame(true);
    const double projection = timeMs(frames, [&] { r.projectSh(dt); });
    r.setShEveryFrame(false);
    const double ao = timeMs(frames, [&] {
        r.updateMeshVertices(scene.mesh.positions, scene.mesh.normals);  // a moving mesh: AO and ground AO
        r.computeAo();
    });
    const double shadowMaps = timeMs(frames, [&] {
        r.setShadows(scene.shadows);  // stale maps: redrawn by the next frame
        r.drawFrame(scene.camera);
    });
    const double draw = timeMs(frames, [&] { r.drawFrame(scene.camera); });
    // The frame after the maps were drawn bakes the catcher's shadows over the ground and keeps the
    // object's lookups on screen (once per still scene; a still frame reads both): the pair of frames less a
    // frame with new maps and a still one.
    const double redrawAndBake = timeMs(frames, [&] {
        r.setShadows(scene.shadows);
        r.drawFrame(scene.camera);
        r.drawFrame(scene.camera);
    });
    const render::PassTimings passes = passTimes(r, [&] { r.drawFrame(scene.camera); });
    const double post = timeMs(frames, [&] { r.applyPost(dt); });
    return {{"steps_ms",
             {{"sh_projection", projection},
              {"ao_object_and_ground", ao},
              {"shadow_maps", std::max(0.0, shadowMaps - draw)},
              {"ground_bake", std::max(0.0, redrawAndBake - shadowMaps - draw)},
              {"draw", draw},
              {"post", post}}},
            {"draw_passes_ms",
             {{"background", passes.ms("background")},
              {"object_and_ground", passes.ms("object and ground")},
              {"resolve", passes.ms("msaa resolve")}}}};
}

// A tracked camera over a still scene (footage): the camera turns by 0.5 degrees about its target, back and
// forth, every frame; the AO, the shadow maps and the shadows baked over the ground stay. Then a moving
// object: every step each frame.
nlohmann::ordered_json motionTimes(render::Renderer& r, const render::Scene& scene, int frames, float dt) {
    int turn = 0;
    const double cameraMoving = timeMs(frames, [&] {
        render::Camera c = scene.camera;
        const float a = (++turn % 2 ? 1.0f : -1.0f) * 0.00872665f;
        const glm::vec3 d = c.position - c.target;
        c.position = c.target + glm::vec3(std::cos(a) * d.x + std::sin(a) * d.z, d.y,
                                          -std::sin(a) * d.x + std::cos(a) * d.z);
        r.render(c, dt);
    });
    const double moving = timeMs(frames, [&] {
        r.updateMeshVertices(scene.mesh.positions, scene.mesh.normals);
        r.setShadows(scene.shadows);
        r.render(scene.camera, dt);
    });
    return {{"camera_moving_frame_ms", cameraMoving}, {"moving_frame_ms", moving}};
}

}  // namespace

int runArBench(int frames, bool json) {
    auto context = gpu::HeadlessContext::create(false);
    render::SceneDesc desc = render::readSceneFile(assetDirectory() / "scenes" / "ar.json");
    desc.post.enabled = true;  // everything on: exposure, paper bloom, glare
    desc.post.settings.bloom.mode = post::BloomMode::Paper;
    desc.post.settings.glare = post::glarePreset(post::GlarePreset::Cross);
    desc.post.settings.exposure.manual = true;
    nlohmann::ordered_json sizes = nlohmann::ordered_json::array();
    for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
        render::Scene scene = render::loadScene(desc);
        scene.plate = resized(*scene.plate, w, h);
        scene.width = w;
        scene.height = h;
        render::Renderer r;
        render::applyScene(r, scene);
        r.render(scene.camera);
        const float dt = 1.0f / 30.0f;
        const nlohmann::ordered_json steps = stepTimes(r, scene, frames, dt);
        const nlohmann::ordered_json still = stillTimes(r, scene, frames, dt);
        const nlohmann::ordered_json motion = motionTimes(r, scene, frames, dt);
        const nlohmann::ordered_json transport = lightTransportTimes(scene, frames, dt);
        // The output path over the plate, without the post chain.
        r.setPost(std::nullopt);
        const nlohmann::ordered_json output = outputTimes(r, scene, frames);
        sizes.push_back({{"width", w},
                         {"height", h},
                         {"still_frame_ms", still["still_frame_ms"]},
                         {"still_fps", 1000.0 / still["still_frame_ms"].get<double>()},
                         {"display_ms", still["display_ms"]},
                         {"msaa_still_frame_ms", still["msaa_still_frame_ms"]},
                         {"msaa_display_ms", still["msaa_display_ms"]},
                         {"camera_moving_frame_ms", motion["camera_moving_frame_ms"]},
                         {"moving_frame_ms", motion["moving_frame_ms"]},
                         {"moving_fps", 1000.0 / motion["moving_frame_ms"].get<double>()},
                         {"steps_ms", steps["steps_ms"]},
                         {"output", output},
                         {"light_transport", transport},
                         {"draw_passes_ms", steps["draw_passes_ms"]}});
    }
    nlohmann::ordered_json j;
    j["renderer"] = context->renderer();
    j["cpu_threads"] = threadCount();
    j["sizes"] = sizes;
    if (json) {
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    }
    printArTable(*context, sizes);
    return 0;
}

}  // namespace arlight::bench
