// `arlight bench lights`: the cost of the lights extracted from the probe. (1) Extraction (automatic
// threshold) and the SH projection of the residual, per shipped probe at 512x256 and 2048x1024, on the CPU.
// (2) The frame at 1280x720 (Suzanne on a ground, a probe with four suns) with 0, 1, 2 and 4 shadowed
// lights against the same frame with the lights unshadowed, in the same run: with the shadow maps kept
// (a static scene) and redrawn every frame (a moving one).
#include "arlight/sh/Lights.h"

#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "BenchUtil.h"
#include "Benchmarks.h"
#include "arlight/core/Assets.h"
#include "arlight/core/Math.h"
#include "arlight/core/Parallel.h"
#include "arlight/envmap/Synthetic.h"
#include "arlight/gpu/Context.h"
#include "arlight/render/Scene.h"
#include "arlight/render/SceneFile.h"
#include "arlight/sh/Projection.h"

namespace arlight::bench {
namespace fs = std::filesystem;

namespace {

// The lights' extraction and the residual's SH projection, per shipped probe, at two sizes.
nlohmann::ordered_json extractionPerProbe() {
    nlohmann::ordered_json probes = nlohmann::ordered_json::array();
    for (const char* name : {"apartment", "park", "sunset", "studio"}) {
        const envmap::EnvMap file =
            envmap::loadEnvMap(assetDirectory() / "hdri" / (std::string(name) + ".exr"));
        for (int w : {512, 2048}) {
            const envmap::EnvMap env =
                file.width() == w ? file : file.convert(envmap::Projection::LatLong, w);
            const int runs = w == 512 ? 9 : 3;
            sh::LightExtraction extraction;
            const double extract = timeMs(
                runs, [&] { extraction = sh::extractLights(env); }, 1);
            const double project = timeMs(
                runs, [&] { (void)sh::projectExact(extraction.residual); }, 1);
            probes.push_back({{"probe", name},
                              {"size", std::to_string(w) + "x" + std::to_string(w / 2)},
                              {"lights", extraction.lights.size()},
                              {"extraction_ms", extract},
                              {"projection_ms", project},
                              {"total_ms", extract + project}});
        }
    }
    return probes;
}

// The table of `arlight bench lights`.
void printLightsTable(const gpu::HeadlessContext& context, const nlohmann::ordered_json& probes,
                      const nlohmann::ordered_json& rows, int width, int height, const render::Scene& scene) {
    std::printf("arlight bench lights: GL renderer %s, CPU threads %d\n\n", context.renderer().c_str(),
                threadCount());
    std::printf("  extraction (automatic threshold) and SH projection of the residual, CPU\n");
    std::printf("  probe       size        lights  extraction ms  projection ms   total ms\n");
    for (const auto& p : probes)
        std::printf("  %-10s  %-10s  %6d  %13.2f  %13.2f  %9.2f\n", p["probe"].get<std::string>().c_str(),
                    p["size"].get<std::string>().c_str(), p["lights"].get<int>(),
                    p["extraction_ms"].get<double>(), p["projection_ms"].get<double>(),
                    p["total_ms"].get<double>());
    std::printf(
        "\n  %dx%d, Suzanne on a ground (%zu triangles), four suns; shadow maps %d^2, PCSS %d + %d taps\n",
        width, height, scene.mesh.triangleCount(), scene.shadows.mapSize, scene.shadows.blockerSamples,
        scene.shadows.filterSamples);
    std::printf("  shadowed lights   static frame ms   x unshadowed   moving frame ms   x unshadowed\n");
    for (const auto& r : rows)
        std::printf("  %15d %17.2f %13.2fx %17.2f %13.2fx\n", r["shadowed_lights"].get<int>(),
                    r["static_frame_ms"].get<double>(), r["static_over_unshadowed"].get<double>(),
                    r["moving_frame_ms"].get<double>(), r["moving_over_unshadowed"].get<double>());
}

}  // namespace

int runLightsBench(int frames, int width, int height, bool json) {
    nlohmann::ordered_json j;
    j["cpu_threads"] = threadCount();

    // (1) Extraction and projection per probe.
    const nlohmann::ordered_json probes = extractionPerProbe();
    j["probes"] = probes;

    // (2) Shadowed lights in the frame: four suns of different sizes over a sky.
    render::SceneDesc desc = render::readSceneFile(assetDirectory() / "scenes" / "demo.json");
    desc.output.width = width;
    desc.output.height = height;
    desc.output.samples = 1;
    desc.post.enabled = false;
    desc.ao.enabled = false;
    desc.ground.enabled = true;
    render::Scene scene = render::loadScene(desc);
    envmap::SunAndSky probe;
    probe.width = 1024;
    probe.skyRadiance = glm::vec3(0.4f, 0.5f, 0.8f);
    probe.groundRadiance = glm::vec3(0.15f);
    const glm::vec3 dirs[4] = {
        {0.6f, 0.7f, 0.4f}, {-0.7f, 0.5f, 0.3f}, {0.2f, 0.6f, -0.8f}, {-0.4f, 0.8f, -0.4f}};
    for (int i = 0; i < 4; ++i)
        probe.suns.push_back({glm::normalize(dirs[i]), (1.0 + i) * PI / 180.0,
                              glm::vec3(3000.0f / static_cast<float>((1 + i) * (1 + i)))});
    scene.environment = envmap::sunAndSky(probe);
    auto context = gpu::HeadlessContext::create(false);
    render::Renderer renderer;
    render::applyScene(renderer, scene);
    renderer.projectSh();
    j["renderer"] = context->renderer();
    j["frame"] = {{"width", width},
                  {"height", height},
                  {"triangles", scene.mesh.triangleCount()},
                  {"lights", renderer.lights().size()}};
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    double base = 0.0;
    for (int shadowed : {0, 1, 2, 4}) {
        render::ShadowSettings s = scene.shadows;
        s.lights = shadowed;
        renderer.setShadows(s);
        // Static: the maps are drawn once and kept. Moving: redrawn every frame (what a deforming or
        // moving object, or a changing probe, costs; setShadows marks them stale).
        const double still = timeMs(frames, [&] { renderer.drawFrame(scene.camera); });
        const double moving = timeMs(frames, [&] {
            renderer.setShadows(s);
            renderer.drawFrame(scene.camera);
        });
        if (shadowed == 0) base = still;
        rows.push_back({{"shadowed_lights", shadowed},
                        {"static_frame_ms", still},
                        {"static_over_unshadowed", still / base},
                        {"moving_frame_ms", moving},
                        {"moving_over_unshadowed", moving / base}});
    }
    j["shadows"] = rows;
    j["shadow_settings"] = {{"map_size", scene.shadows.mapSize},
                            {"blocker_samples", scene.shadows.blockerSamples},
                            {"filter_samples", scene.shadows.filterSamples}};

    if (json) {
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    }
    printLightsTable(*context, probes, rows, width, height, scene);
    return 0;
}

}  // namespace arlight::bench
