#include <epoxy/gl.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "BenchUtil.h"
#include "Commands.h"
#include "arlight/core/Assets.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/core/Parallel.h"
#include "arlight/gpu/Context.h"
#include "arlight/render/Scene.h"
#include "arlight/render/SceneFile.h"
#include "arlight/sh/Projection.h"

namespace arlight::tool {
namespace fs = std::filesystem;

namespace {
struct BenchOptions {
    std::string what = "ibl";
    bool json = false;
    int frames = 30, width = 1280, height = 720, samples = 1;
    AoBenchOptions ao;
};

}  // namespace

Action addBenchCommand(CLI::App& app) {
    auto o = std::make_shared<BenchOptions>();
    CLI::App* cmd = app.add_subcommand(
        "bench",
        "Benchmarks. 'ibl' reproduces the paper's Figure 9: frame time at 1280x720 rendering\n"
        "Suzanne with the SH projection redone every frame on the GPU, for N = 2..256, and the\n"
        "exact projection alone on the CPU and the GPU for a 512x256 and a 2048x1024 probe.\n"
        "'ao' reproduces Figure 10 (64, 256, 1024 vertices) and continues to 1M vertices: time per\n"
        "AO update for all pairs and the tree, CPU and GPU, growth exponents, error against Embree.\n"
        "'post' times each post effect and the whole chain at 1280x720 and 1920x1080 against the\n"
        "frame without effects.\n"
        "'lights' times the extraction of the probe's lights with the SH projection of the residual\n"
        "(each shipped probe, 512x256 and 2048x1024) and the frame with 0, 1, 2 and 4 shadowed lights.\n"
        "'probe' times the per-frame relight of a changing environment: SH projection and specular\n"
        "prefilter, CPU and GPU, for 256x128 to 2048x1024 probes.\n"
        "'ar' times the full AR frame of the AR demo and its steps at 1280x720 and 1920x1080.\n"
        "'frame' reproduces Figure 13: every technique together on Suzanne, and each alone (Figures 9-12),\n"
        "at 1280x720 and 1920x1080, beside the paper's figures.");
    cmd->add_option("what", o->what, "Benchmark to run: ibl, ao, post, lights, probe, ar or frame")
        ->check(CLI::IsMember({"ibl", "ao", "post", "lights", "probe", "ar", "frame"}))
        ->capture_default_str();
    cmd->add_option("--max-vertices", o->ao.maxVertices, "ao: largest mesh (vertices)")
        ->check(CLI::Range(64, 1 << 22))
        ->capture_default_str();
    cmd->add_option("--budget", o->ao.budgetSeconds,
                    "ao: skip a measurement estimated to take longer than this (seconds)")
        ->check(CLI::Range(0.1, 1e5))
        ->capture_default_str();
    cmd->add_option("--raytrace-max", o->ao.raytraceMaxVertices, "ao: largest mesh measured against Embree")
        ->check(CLI::Range(0, 1 << 22))
        ->capture_default_str();
    cmd->add_flag("--json", o->json, "Print the results as JSON");
    cmd->add_option("--frames", o->frames, "Timed frames per row")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    cmd->add_option("--width", o->width, "Frame width")->check(CLI::Range(1, 16384))->capture_default_str();
    cmd->add_option("--height", o->height, "Frame height")
        ->check(CLI::Range(1, 16384))
        ->capture_default_str();
    cmd->add_option("--samples", o->samples, "MSAA samples of the frame")
        ->check(CLI::IsMember({1, 2, 4, 8}))
        ->capture_default_str();
    return [o]() {
        if (o->what == "post") return runPostBench(o->frames, o->json);
        if (o->what == "probe") return runProbeBench(o->frames, o->json);
        if (o->what == "ar") return runArBench(o->frames, o->json);
        if (o->what == "frame") return runFrameBench(o->frames, o->json);
        if (o->what == "lights") return runLightsBench(o->frames, o->width, o->height, o->json);
        if (o->what == "ao") {
            o->ao.json = o->json;
            return runAoBench(o->ao);
        }
        render::SceneDesc desc = render::readSceneFile(assetDirectory() / "scenes" / "demo.json");
        desc.output.width = o->width;
        desc.output.height = o->height;
        desc.output.samples = o->samples;
        desc.sh.window = 0.0;
        desc.post.enabled = false;  // Figure 9 is the lighting alone; `bench post` times the effects
        desc.ao.enabled = false;    // and `bench ao` the occlusion
        const render::Scene scene = render::loadScene(desc);
        auto context = gpu::HeadlessContext::create(false);
        render::Renderer renderer;
        render::applyScene(renderer, scene);

        nlohmann::json j;
        j["renderer"] = context->renderer();
        j["egl_platform"] = context->platform();
        j["cpu_threads"] = threadCount();
        j["frame"] = {{"width", o->width},
                      {"height", o->height},
                      {"msaa", o->samples},
                      {"triangles", scene.mesh.triangleCount()}};
        // Frame time with the uniform N x N projection redone every frame.
        nlohmann::json rows = nlohmann::json::array();
        for (int n : {2, 8, 16, 32, 64, 128, 256}) {
            renderer.setShProjection(render::ShMethod::Uniform, n);
            const double frame = timeMs(o->frames, [&] { renderer.render(scene.camera); });
            const double projection = timeMs(o->frames, [&] { renderer.projectSh(); });
            rows.push_back(
                {{"n", n}, {"frame_ms", frame}, {"fps", 1000.0 / frame}, {"projection_ms", projection}});
        }
        // Per-pass times (each fenced by glFinish) of one 32 x 32 frame.
        renderer.setShProjection(render::ShMethod::Uniform, 32);
        renderer.setTiming(true);
        renderer.render(scene.camera);
        const render::PassTimings pt = renderer.lastTimings();
        renderer.setTiming(false);
        j["passes_ms"] = nlohmann::json::object();
        for (const render::PassTime& p : pt.passes) j["passes_ms"][p.name] = p.ms;
        renderer.setShProjection(render::ShMethod::Exact, 1);
        const double exactFrame = timeMs(o->frames, [&] { renderer.render(scene.camera); });
        j["uniform"] = rows;
        j["exact_frame"] = {{"frame_ms", exactFrame}, {"fps", 1000.0 / exactFrame}};

        // The exact projection alone, CPU and GPU, at two probe sizes.
        nlohmann::json exact = nlohmann::json::array();
        for (int width : {512, 2048}) {
            const envmap::EnvMap env = scene.environment.convert(envmap::Projection::LatLong, width);
            const auto t0 = Clock::now();
            const int cpuRuns = width == 512 ? 10 : 3;
            for (int i = 0; i < cpuRuns; ++i) (void)sh::projectExact(env);
            const double cpu = msSince(t0) / cpuRuns;
            render::EnvironmentSettings settings = scene.environmentSettings;
            settings.specularSize = 16;
            settings.specularLevels = 2;
            settings.specularSamples = 4;
            renderer.setEnvironment(env, settings);
            const double gpu = timeMs(o->frames, [&] { renderer.projectSh(); });
            exact.push_back({{"probe", std::to_string(width) + "x" + std::to_string(width / 2)},
                             {"cpu_ms", cpu},
                             {"gpu_ms", gpu}});
        }
        j["exact_projection"] = exact;

        if (o->json) {
            std::printf("%s\n", j.dump(2).c_str());
            return 0;
        }
        std::printf("arlight bench ibl: %dx%d, MSAA %d, Suzanne (%zu triangles), park.exr\n", o->width,
                    o->height, o->samples, scene.mesh.triangleCount());
        std::printf("GL renderer: %s (EGL %s), CPU threads: %d\n\n", context->renderer().c_str(),
                    context->platform().c_str(), threadCount());
        std::printf("  SH samples    frame ms      FPS   projection ms\n");
        for (const auto& r : rows)
            std::printf("  %4d x %-4d %10.2f %8.1f %12.3f\n", r["n"].get<int>(), r["n"].get<int>(),
                        r["frame_ms"].get<double>(), r["fps"].get<double>(),
                        r["projection_ms"].get<double>());
        std::printf("  exact       %10.2f %8.1f\n\n", exactFrame, 1000.0 / exactFrame);
        std::printf("  time per pass at 32 x 32 (fenced):");
        for (const render::PassTime& p : pt.passes) std::printf(" %s %.2f ms,", p.name.c_str(), p.ms);
        std::printf("\n\n");
        std::printf("  exact projection alone    CPU ms     GPU ms\n");
        for (const auto& e : exact)
            std::printf("  %-22s %9.2f %10.3f\n", e["probe"].get<std::string>().c_str(),
                        e["cpu_ms"].get<double>(), e["gpu_ms"].get<double>());
        return 0;
    };
}

}  // namespace arlight::tool
