// `arlight bench probe`: the per-frame relighting of a changing environment. For 256x128 to 2048x1024
// probes: the SH projection (the paper's uniform N x N with N = 32 and 128, and the exact sum) and the
// specular prefilter, on the CPU (the reference code) and the GPU (what Renderer::updateEnvironment and
// projectSh run each frame), and the whole relight (upload + prefilter + projection) on the GPU, with the
// renderer's default prefilter and with the per-frame configuration (64^2 faces, 32 samples).
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "BenchUtil.h"
#include "Benchmarks.h"
#include "arlight/core/Assets.h"
#include "arlight/core/Parallel.h"
#include "arlight/envmap/Prefilter.h"
#include "arlight/gpu/Context.h"
#include "arlight/render/Renderer.h"
#include "arlight/sh/Projection.h"

namespace arlight::bench {
namespace fs = std::filesystem;

namespace {

// The table of `arlight bench probe`.
void printProbeTable(const gpu::HeadlessContext& context, const render::EnvironmentSettings& settings,
                     const nlohmann::ordered_json& rows) {
    std::printf(
        "arlight bench probe: GL renderer %s, CPU threads %d; prefilter %d^2 faces, %d levels, %d samples\n",
        context.renderer().c_str(), threadCount(), settings.specularSize, settings.specularLevels,
        settings.specularSamples);
    std::printf(
        "target: the whole relight (upload, prefilter, projection) of a 512x256 probe under 10 ms on "
        "llvmpipe\n\n");
    std::printf(
        "  probe        SH uniform 32       SH uniform 128      SH exact            prefilter            "
        "relight, GPU ms: defaults | per frame\n");
    std::printf(
        "               CPU ms   GPU ms     CPU ms   GPU ms     CPU ms   GPU ms     CPU ms  GPU ms*     "
        "exact  unif. 32 |  exact  unif. 32\n");
    for (const auto& r : rows)
        std::printf(
            "  %-10s %8.2f %8.2f   %8.2f %8.2f   %8.2f %8.2f   %8.1f %8.2f   %7.2f %7.2f  | %6.2f %7.2f\n",
            r["probe"].get<std::string>().c_str(), r["uniform_32"]["cpu_ms"].get<double>(),
            r["uniform_32"]["gpu_ms"].get<double>(), r["uniform_128"]["cpu_ms"].get<double>(),
            r["uniform_128"]["gpu_ms"].get<double>(), r["exact"]["cpu_ms"].get<double>(),
            r["exact"]["gpu_ms"].get<double>(), r["prefilter"]["cpu_ms"].get<double>(),
            r["prefilter"]["gpu_update_ms"].get<double>(), r["relight_gpu_ms"]["exact"].get<double>(),
            r["relight_gpu_ms"]["uniform_32"].get<double>(),
            r["per_frame_relight_gpu_ms"]["exact"].get<double>(),
            r["per_frame_relight_gpu_ms"]["uniform_32"].get<double>());
    std::printf("\n  * Renderer::updateEnvironment with the defaults: the upload and the prefilter.\n");
    std::printf(
        "  relight: updateEnvironment + projectSh; per frame: 64^2 faces, 32 samples (specular.size, "
        "specular.samples).\n");
}

}  // namespace

int runProbeBench(int frames, bool json) {
    auto context = gpu::HeadlessContext::create(false);
    const envmap::EnvMap probe = envmap::loadEnvMap(assetDirectory() / "hdri" / "apartment.exr");
    render::EnvironmentSettings settings;  // the renderer's defaults: 128^2 faces, 6 levels, 128 samples
    settings.lights.maxLights = 0;         // the cheapest per-frame update (docs/probes.md)
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (int width : {256, 512, 1024, 2048}) {
        const envmap::EnvMap env =
            probe.width() == width ? probe : probe.convert(envmap::Projection::LatLong, width);
        render::Renderer r;
        r.resize(8, 8, 1);
        r.setEnvironment(env, settings);
        r.setShEveryFrame(true);  // (the projection alone is timed on an unchanged probe)
        const int cpuRuns = width <= 512 ? 5 : 2;
        nlohmann::ordered_json row;
        row["probe"] = std::to_string(width) + "x" + std::to_string(width / 2);
        for (int n : {32, 128}) {
            r.setShProjection(render::ShMethod::Uniform, n);
            row["uniform_" + std::to_string(n)] = {
                {"cpu_ms", timeMs(
                               cpuRuns, [&] { (void)sh::projectUniform(env, n); }, 1)},
                {"gpu_ms", timeMs(frames, [&] { r.projectSh(); })}};
        }
        r.setShProjection(render::ShMethod::Exact, 1);
        row["exact"] = {{"cpu_ms", timeMs(
                                       cpuRuns, [&] { (void)sh::projectExact(env); }, 1)},
                        {"gpu_ms", timeMs(frames, [&] { r.projectSh(); })}};
        const double cpuPrefilter = timeMs(
            width <= 512 ? 2 : 1,
            [&] {
                (void)envmap::prefilterGgx(env, settings.specularSize, settings.specularLevels,
                                           settings.specularSamples);
            },
            0);
        // GPU: the whole per-frame update (upload, prefilter), then with a projection: with the defaults,
        // and with the per-frame configuration (64^2 faces, 32 samples; docs/probes.md).
        const double update = timeMs(frames, [&] { r.updateEnvironment(env); });
        auto relight = [&](render::ShMethod method) {
            r.setShProjection(method, 32);
            return timeMs(frames, [&] {
                r.updateEnvironment(env);
                r.projectSh(1.0f / 30.0f);
            });
        };
        row["prefilter"] = {{"cpu_ms", cpuPrefilter}, {"gpu_update_ms", update}};
        row["relight_gpu_ms"] = {{"exact", relight(render::ShMethod::Exact)},
                                 {"uniform_32", relight(render::ShMethod::Uniform)}};
        render::EnvironmentSettings perFrame = settings;
        perFrame.specularSize = 64;
        perFrame.specularSamples = 32;
        r.setEnvironment(env, perFrame);
        row["per_frame_relight_gpu_ms"] = {{"exact", relight(render::ShMethod::Exact)},
                                           {"uniform_32", relight(render::ShMethod::Uniform)}};
        rows.push_back(row);
    }
    nlohmann::ordered_json j;
    j["renderer"] = context->renderer();
    j["cpu_threads"] = threadCount();
    j["prefilter_settings"] = {{"face", settings.specularSize},
                               {"levels", settings.specularLevels},
                               {"samples", settings.specularSamples}};
    j["probes"] = rows;
    if (json) {
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    }
    printProbeTable(*context, settings, rows);
    return 0;
}

}  // namespace arlight::bench
