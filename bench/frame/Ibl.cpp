// `arlight bench ibl`: the paper's Figure 9 - the frame with the SH projection redone every frame on the
// GPU for N = 2..256, and the exact projection alone on the CPU and the GPU.
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "BenchUtil.h"
#include "Benchmarks.h"
#include "arlight/core/Assets.h"
#include "arlight/core/Parallel.h"
#include "arlight/gpu/Context.h"
#include "arlight/render/Scene.h"
#include "arlight/render/SceneFile.h"
#include "arlight/sh/Projection.h"

namespace arlight::bench {

namespace {

// The table of `arlight bench ibl`.
void printIblTable(const gpu::HeadlessContext& context, const render::Scene& scene, int width, int height,
                   int samples, const nlohmann::json& rows, double exactFrame, const render::PassTimings& pt,
                   const nlohmann::json& exact) {
    std::printf("arlight bench ibl: %dx%d, MSAA %d, Suzanne (%zu triangles), park.exr\n", width, height,
                samples, scene.mesh.triangleCount());
    std::printf("GL renderer: %s (EGL %s), CPU threads: %d\n\n", context.renderer().c_str(),
                context.platform().c_str(), threadCount());
    std::printf("  SH samples    frame ms      FPS   projection ms\n");
    for (const auto& r : rows)
        std::printf("  %4d x %-4d %10.2f %8.1f %12.3f\n", r["n"].get<int>(), r["n"].get<int>(),
                    r["frame_ms"].get<double>(), r["fps"].get<double>(), r["projection_ms"].get<double>());
    std::printf("  exact       %10.2f %8.1f\n\n", exactFrame, 1000.0 / exactFrame);
    std::printf("  time per pass at 32 x 32 (fenced):");
    for (const render::PassTime& p : pt.passes) std::printf(" %s %.2f ms,", p.name.c_str(), p.ms);
    std::printf("\n\n");
    std::printf("  exact projection alone    CPU ms     GPU ms\n");
    for (const auto& e : exact)
        std::printf("  %-22s %9.2f %10.3f\n", e["probe"].get<std::string>().c_str(),
                    e["cpu_ms"].get<double>(), e["gpu_ms"].get<double>());
}

}  // namespace

int runIblBench(int frames, int width, int height, int samples, bool json) {
    render::SceneDesc desc = render::readSceneFile(assetDirectory() / "scenes" / "demo.json");
    desc.output.width = width;
    desc.output.height = height;
    desc.output.samples = samples;
    desc.sh.window = 0.0;
    desc.post.enabled = false;  // Figure 9 is the lighting alone; `bench post` times the effects
    desc.ao.enabled = false;    // and `bench ao` the occlusion
    const render::Scene scene = render::loadScene(desc);
    auto context = gpu::HeadlessContext::create(false);
    render::Renderer renderer;
    render::applyScene(renderer, scene);
    renderer.setShEveryFrame(true);  // Figure 9: the projection every frame

    nlohmann::json j;
    j["renderer"] = context->renderer();
    j["egl_platform"] = context->platform();
    j["cpu_threads"] = threadCount();
    j["frame"] = {
        {"width", width}, {"height", height}, {"msaa", samples}, {"triangles", scene.mesh.triangleCount()}};
    // Frame time with the uniform N x N projection redone every frame.
    nlohmann::json rows = nlohmann::json::array();
    for (int n : {2, 8, 16, 32, 64, 128, 256}) {
        renderer.setShProjection(render::ShMethod::Uniform, n);
        const double frame = timeMs(frames, [&] { renderer.render(scene.camera); });
        const double projection = timeMs(frames, [&] { renderer.projectSh(); });
        rows.push_back(
            {{"n", n}, {"frame_ms", frame}, {"fps", 1000.0 / frame}, {"projection_ms", projection}});
    }
    // Per-pass times (each fenced by glFinish) of one 32 x 32 frame.
    renderer.setShProjection(render::ShMethod::Uniform, 32);
    const render::PassTimings pt = passTimes(renderer, [&] { renderer.render(scene.camera); });
    j["passes_ms"] = nlohmann::json::object();
    for (const render::PassTime& p : pt.passes) j["passes_ms"][p.name] = p.ms;
    renderer.setShProjection(render::ShMethod::Exact, 1);
    const double exactFrame = timeMs(frames, [&] { renderer.render(scene.camera); });
    j["uniform"] = rows;
    j["exact_frame"] = {{"frame_ms", exactFrame}, {"fps", 1000.0 / exactFrame}};

    // The exact projection alone, CPU and GPU, at two probe sizes.
    nlohmann::json exact = nlohmann::json::array();
    for (int probeWidth : {512, 2048}) {
        const envmap::EnvMap env = scene.environment.convert(envmap::Projection::LatLong, probeWidth);
        const auto t0 = Clock::now();
        const int cpuRuns = probeWidth == 512 ? 10 : 3;
        for (int i = 0; i < cpuRuns; ++i) (void)sh::projectExact(env);
        const double cpu = msSince(t0) / cpuRuns;
        render::EnvironmentSettings settings = scene.environmentSettings;
        settings.specularSize = 16;
        settings.specularLevels = 2;
        settings.specularSamples = 4;
        renderer.setEnvironment(env, settings);
        const double gpu = timeMs(frames, [&] { renderer.projectSh(); });
        exact.push_back({{"probe", std::to_string(probeWidth) + "x" + std::to_string(probeWidth / 2)},
                         {"cpu_ms", cpu},
                         {"gpu_ms", gpu}});
    }
    j["exact_projection"] = exact;

    if (json) {
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    }
    printIblTable(*context, scene, width, height, samples, rows, exactFrame, pt, exact);
    return 0;
}

}  // namespace arlight::bench
