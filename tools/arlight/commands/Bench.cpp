// `arlight bench`: the benchmarks of bench/frame (Benchmarks.h), on this machine's GL.
#include <cstdio>
#include <memory>
#include <string>

#include "../Commands.h"
#include "Benchmarks.h"

namespace arlight::tool {

namespace {
struct BenchOptions {
    std::string what = "ibl";
    bool json = false;
    int frames = 30, width = 1280, height = 720, samples = 1;
    bench::AoBenchOptions ao;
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
        if (o->what == "post") return bench::runPostBench(o->frames, o->json);
        if (o->what == "probe") return bench::runProbeBench(o->frames, o->json);
        if (o->what == "ar") return bench::runArBench(o->frames, o->json);
        if (o->what == "frame") return bench::runFrameBench(o->frames, o->json);
        if (o->what == "lights") return bench::runLightsBench(o->frames, o->width, o->height, o->json);
        if (o->what == "ao") {
            o->ao.json = o->json;
            return bench::runAoBench(o->ao);
        }
        return bench::runIblBench(o->frames, o->width, o->height, o->samples, o->json);
    };
}

}  // namespace arlight::tool
